#include "sweep/mpi_session.hpp"

#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <string>

namespace chuteflow::sweep {

MpiSession::MpiSession() {
    // One rank alone is a local sweep.
    for (const char* v : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE"})
        if (const char* n = std::getenv(v); n && std::string(n) == "1") return;
    throw std::runtime_error("this chuteflow was built without MPI (install libopenmpi-dev and "
                             "rebuild) but runs under an MPI launcher: each rank would run "
                             "every point");
}
MpiSession::~MpiSession() = default;
void MpiSession::barrier() const {}
int MpiSession::sum(int value) const {
    return value;
}

} // namespace chuteflow::sweep
