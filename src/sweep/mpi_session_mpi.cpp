#include "sweep/mpi_session.hpp"

#include <mpi.h>

namespace chuteflow::sweep {

MpiSession::MpiSession() {
    int provided = 0;
    MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
    MPI_Comm_rank(MPI_COMM_WORLD, &rank_);
    MPI_Comm_size(MPI_COMM_WORLD, &size_);
}

MpiSession::~MpiSession() {
    MPI_Finalize();
}

void MpiSession::barrier() const {
    MPI_Barrier(MPI_COMM_WORLD);
}

int MpiSession::sum(int value) const {
    int total = 0;
    MPI_Allreduce(&value, &total, 1, MPI_INT, MPI_SUM, MPI_COMM_WORLD);
    return total;
}

} // namespace chuteflow::sweep
