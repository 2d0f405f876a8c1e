#pragma once
// MPI for `mpirun -np K chuteflow sweep ...`: the ranks share the points, rank 0 writes
// the tables. Built with OpenMPI when CMake finds it (mpi_session_mpi.cpp); without it
// (mpi_session_none.cpp) a launch under mpirun with more than one rank is refused, since
// the ranks would all run every point.
namespace chuteflow::sweep {

// Whether this process was started by an MPI launcher (mpirun, srun with PMI/PMIx).
bool launched_by_mpi();

class MpiSession {
public:
    MpiSession(); // MPI_Init (threads funneled); throws std::runtime_error without MPI
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;
    int rank() const { return rank_; }
    int size() const { return size_; }
    void barrier() const;
    int sum(int value) const; // over the ranks, on every rank

private:
    int rank_ = 0, size_ = 1;
};

} // namespace chuteflow::sweep
