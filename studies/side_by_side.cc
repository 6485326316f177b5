#include "studies/side_by_side.h"

#include "coupling/job_ranks.h"
#include "coupling/progress_line.h"
#include "coupling/stop_request.h"

#include <algorithm>
#include <atomic>
#include <mutex>
#include <thread>

namespace softimpact::studies {

using coupling::stop_signal;
using coupling::Stopped;

std::vector<std::exception_ptr> run_side_by_side(int jobs, std::size_t count,
                                                 const std::function<void(std::size_t)>& job) {
  std::vector<std::exception_ptr> errors(count);
  std::atomic<std::size_t> next{0};
  auto worker = [&] {
    // Once a stop is asked for, no job starts: a job started after it (a child run that never
    // saw the signal) would run to its end before the command could stop.
    for (std::size_t k; !stop_signal() && (k = next++) < count;) {
      try {
        job(k);
      } catch (...) {
        errors[k] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  try {
    for (int t = 1; t < jobs && static_cast<std::size_t>(t) < count; ++t)
      pool.emplace_back(worker);
  } catch (...) { // no more threads: the ones started and this one finish the work
  }
  worker();
  for (std::thread& t : pool)
    t.join();
  // The jobs that never started were stopped too (next may have passed count: clamp).
  for (std::size_t k = std::min<std::size_t>(next, count); k < count; ++k)
    errors[k] = std::make_exception_ptr(Stopped(stop_signal()));
  return errors;
}

void run_share_on_ranks(int jobs, std::size_t count, const std::string& command,
                        const std::string& items, const std::function<void(std::size_t)>& task) {
  const std::vector<std::size_t> mine = coupling::this_ranks_share(count);
  coupling::ProgressLine line(coupling::job_size() > 1 ? command + " (rank 0's share)" : command);
  std::mutex progress;
  std::size_t done = 0;
  coupling::on_every_job_rank_or_throw(
      coupling::caught([&] {
        const auto errors = run_side_by_side(jobs, mine.size(), [&](std::size_t k) {
          task(mine[k]);
          const std::lock_guard<std::mutex> lock(progress);
          ++done;
          if (coupling::job_rank() == 0)
            line.update(double(done) / mine.size(),
                        std::to_string(done) + " of " + std::to_string(mine.size()) + " " + items);
        });
        for (const std::exception_ptr& e : errors)
          if (e)
            std::rethrow_exception(e);
      }),
      command);
  line.finish();
}

} // namespace softimpact::studies
