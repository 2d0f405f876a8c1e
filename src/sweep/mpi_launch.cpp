#include "sweep/mpi_session.hpp"

#include <cstdlib>
#include <initializer_list>

namespace chuteflow::sweep {

bool launched_by_mpi() {
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "PMIX_RANK", "PMI_RANK"})
        if (std::getenv(v)) return true;
    return false;
}

} // namespace chuteflow::sweep
