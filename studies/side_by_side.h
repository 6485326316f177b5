#pragma once
// Independent jobs side by side on threads of one process: the tests of a study, the runs of
// an experiment. A stop asked for (coupling/stop_request.h) starts no further job.
#include <cstddef>
#include <exception>
#include <functional>
#include <vector>

namespace softimpact::studies {

// Runs job(0), ..., job(count - 1), up to `jobs` at a time (this thread and jobs - 1 more, or
// fewer if no more threads can be had), taking them in index order; none starts once a stop
// signal has come. Returns what each job threw (null for those that did not; Stopped for those
// that never started), once all are done.
std::vector<std::exception_ptr> run_side_by_side(int jobs, std::size_t count,
                                                 const std::function<void(std::size_t)>& job);

} // namespace softimpact::studies
