#include "dem/thread_team.h"

#include <chrono>
#include <stdexcept>
#include <string>

namespace softimpact::dem {

namespace {

// A wait that spins first, then yields the core: with more members than cores (a team
// larger than the machine), a member that spins would hold the core that the member it waits
// for needs.
class Backoff {
public:
  void pause() {
    if (spins_ < 2000) {
      ++spins_;
#if defined(__x86_64__) || defined(__i386__)
      __builtin_ia32_pause();
#endif
    } else {
      std::this_thread::yield();
    }
  }

private:
  int spins_ = 0;
};

// How long a member spins for the next call before it sleeps: a DEM step's serial parts
// (the target's contacts, the caller's bookkeeping) take a few µs, a neighbour build's
// serial part about 100 µs.
constexpr auto spin_time = std::chrono::microseconds(200);

// What a member waiting at a barrier meets when another member has failed: it leaves the
// work, so that the call returns with the first error instead of waiting for ever.
struct TeamAborted {};

} // namespace

ThreadTeam::ThreadTeam(int size) : size_(size) {
  if (size < 1)
    throw std::invalid_argument("ThreadTeam: size must be >= 1, got " + std::to_string(size));
  threads_.reserve(size - 1);
  try {
    for (int m = 1; m < size; ++m)
      threads_.emplace_back([this, m] { serve(m); });
  } catch (...) {
    stop(); // the threads already started must end before this object goes
    throw;
  }
}

ThreadTeam::~ThreadTeam() {
  stop();
}

void ThreadTeam::stop() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_.store(true);
    epoch_.fetch_add(1);
  }
  wake_.notify_all();
  for (std::thread& t : threads_)
    t.join();
}

void ThreadTeam::finish(int member, const std::function<void(int)>& work) {
  try {
    work(member);
  } catch (const TeamAborted&) {
    // another member failed first; its error is the one the caller gets
  } catch (...) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!error_)
      error_ = std::current_exception();
    aborted_.store(true);
  }
}

void ThreadTeam::run(const std::function<void(int)>& work) {
  if (size_ == 1) {
    work(0);
    return;
  }
  work_ = &work;
  error_ = nullptr;
  aborted_.store(false, std::memory_order_relaxed);
  arrived_.store(0, std::memory_order_relaxed); // a failed call may have left arrivals
  done_.store(0, std::memory_order_relaxed);
  // Sequentially consistent, with the members' check before they sleep: either a member sees
  // the new epoch, or this sees it asleep and wakes it.
  epoch_.fetch_add(1);
  if (sleeping_.load() > 0) {
    std::lock_guard<std::mutex> lock(mutex_);
    wake_.notify_all();
  }
  finish(0, work);
  Backoff wait;
  while (done_.load(std::memory_order_acquire) != size_ - 1)
    wait.pause();
  work_ = nullptr;
  if (error_)
    std::rethrow_exception(error_);
}

void ThreadTeam::barrier() {
  if (size_ == 1)
    return;
  const std::uint64_t e = barrier_epoch_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == size_) {
    arrived_.store(0, std::memory_order_relaxed);
    barrier_epoch_.store(e + 1, std::memory_order_release);
  } else {
    Backoff wait;
    while (barrier_epoch_.load(std::memory_order_acquire) == e) {
      if (aborted_.load(std::memory_order_relaxed))
        throw TeamAborted{};
      wait.pause();
    }
  }
}

void ThreadTeam::serve(int member) {
  std::uint64_t seen = 0;
  for (;;) {
    auto since = std::chrono::steady_clock::now();
    std::uint64_t e;
    int spins = 0;
    Backoff wait;
    while ((e = epoch_.load(std::memory_order_acquire)) == seen) {
      wait.pause();
      if (++spins % 256 == 0 && std::chrono::steady_clock::now() - since > spin_time) {
        std::unique_lock<std::mutex> lock(mutex_);
        sleeping_.fetch_add(1);
        wake_.wait(lock, [&] { return epoch_.load() != seen; });
        sleeping_.fetch_sub(1);
        since = std::chrono::steady_clock::now();
      }
    }
    seen = e;
    if (stop_.load())
      return;
    finish(member, *work_);
    done_.fetch_add(1, std::memory_order_release);
  }
}

} // namespace softimpact::dem
