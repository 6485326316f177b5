#pragma once
// Independent jobs side by side on threads of one process: the tests of a study, the runs of
// an experiment. A stop asked for (coupling/stop_request.h) starts no further job.
#include <cstddef>
#include <exception>
#include <functional>
#include <string>
#include <vector>

namespace softimpact::studies {

// Runs job(0), ..., job(count - 1), up to `jobs` at a time (this thread and jobs - 1 more, or
// fewer if no more threads can be had), taking them in index order; none starts once a stop
// signal has come. Returns what each job threw (null for those that did not; Stopped for those
// that never started), once all are done.
std::vector<std::exception_ptr> run_side_by_side(int jobs, std::size_t count,
                                                 const std::function<void(std::size_t)>& job);

// A study's tasks 0 .. count - 1 over the MPI ranks (coupling::this_ranks_share), each rank's
// share side by side as run_side_by_side runs them, with a progress line on rank 0 ("`command`
// (rank 0's share)" under several ranks, counting `items`); throws on every rank, naming
// `command`, once any task of any rank has thrown (coupling::on_every_job_rank_or_throw).
void run_share_on_ranks(int jobs, std::size_t count, const std::string& command,
                        const std::string& items, const std::function<void(std::size_t)>& task);

} // namespace softimpact::studies
