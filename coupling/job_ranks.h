#pragma once
// The processes an ensemble of bags is spread over (`mpirun -np N softimpact coupled --seeds`,
// `paper --seeds`): MPI's ranks when mpirun started this process, else this process alone. A
// process that no launcher started never initialises MPI for this. MPI comes with the plate:
// a build without it refuses a launch on several ranks.
#include <cstddef>
#include <exception>
#include <string>
#include <vector>

namespace softimpact::coupling {

// The rank count a launcher (OpenMPI's mpirun, MPICH's hydra) put in the environment, 0 if
// none did.
int launched_ranks();
// Whether an environment entry ("NAME=value") is one a launcher sets for its ranks: a child
// process of a rank must not see them, or it would take itself for that rank.
bool is_launcher_entry(const char* entry);

// The job's processes (1 without a launcher); throws std::invalid_argument on a launch of
// several ranks in a build without MPI.
int job_size();
int job_rank();
// This rank's share of `count` jobs: every job_size()-th index from job_rank(), in order.
std::vector<std::size_t> this_ranks_share(std::size_t count);
// The job's processes on this machine, this one included (collective).
int job_ranks_here();
// Whether `condition` holds on every rank (collective).
bool on_every_job_rank(bool condition);
// The ranks agree before their next step together (collective): a rank whose part failed
// (`mine` not null) rethrows its error, the others throw too, naming the failure, so that no
// rank waits for one that has left.
void on_every_job_rank_or_throw(const std::exception_ptr& mine, const std::string& command);
// What `work` threw, or null.
template <class Work> std::exception_ptr caught(Work&& work) {
  try {
    work();
  } catch (...) {
    return std::current_exception();
  }
  return nullptr;
}
// Rank 0's text, on every rank (collective).
std::string from_first_job_rank(const std::string& text);
// Every rank's text in rank order, on rank 0; empty elsewhere (collective).
std::vector<std::string> gathered_at_first_job_rank(const std::string& text);

} // namespace softimpact::coupling
