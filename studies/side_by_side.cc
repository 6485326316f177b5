#include "studies/side_by_side.h"

#include "coupling/stop_request.h"

#include <algorithm>
#include <atomic>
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

} // namespace softimpact::studies
