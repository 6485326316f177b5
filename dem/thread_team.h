#pragma once
// A team of threads that live as long as the team and wait for work by spinning on one
// shared word. A DEM step forks and joins three times; an OpenMP parallel region costs about
// 3.5 µs per fork and join on a VM whose two vCPUs take 400 ns to pass a cache line back and
// forth, where one word written by the caller and one counter written by the members cost
// about 0.9 µs (docs/performance.md). A member that has waited for some 200 µs sleeps until
// the next call, so an idle team does not hold a core.
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <exception>
#include <functional>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

namespace softimpact::dem {

class ThreadTeam {
public:
  // size >= 1 members: the caller of run() and size - 1 threads started here.
  explicit ThreadTeam(int size);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return size_; }
  // Runs work(m) for every member m, m = 0 on the calling thread, and returns once all have
  // returned; the first exception thrown by any member is rethrown here. One caller at a
  // time, and not from inside work.
  void run(const std::function<void(int)>& work);
  // For work inside run(): returns once every member has called it. If a member has thrown
  // instead, the others leave their work here, and run() rethrows that member's error.
  void barrier();

private:
  void serve(int member);
  void stop();
  void finish(int member, const std::function<void(int)>& work);

  const int size_;
  std::vector<std::thread> threads_;
  const std::function<void(int)>* work_ = nullptr;
  // Each word that one thread writes and the others poll has a cache line of its own.
  alignas(64) std::atomic<std::uint64_t> epoch_{0};
  alignas(64) std::atomic<int> done_{0};
  alignas(64) std::atomic<int> arrived_{0};
  alignas(64) std::atomic<std::uint64_t> barrier_epoch_{0};
  alignas(64) std::atomic<int> sleeping_{0};
  std::atomic<bool> aborted_{false};
  std::mutex mutex_;
  std::condition_variable wake_;
  std::atomic<bool> stop_{false};
  std::exception_ptr error_;
};

// A team held by an object whose copies and moves start without one: a team serves one caller
// at a time, and a borrowed team must not outlive its lender. Handle is the owner's
// std::unique_ptr<ThreadTeam> or a borrower's ThreadTeam*; an empty handle is made anew when
// needed.
template <class Handle> struct TeamHandle {
  Handle team{};
  TeamHandle() = default;
  TeamHandle(const TeamHandle&) {}
  TeamHandle(TeamHandle&&) noexcept {}
  TeamHandle& operator=(const TeamHandle&) {
    team = Handle{};
    return *this;
  }
  TeamHandle& operator=(TeamHandle&&) noexcept {
    team = Handle{};
    return *this;
  }
};

} // namespace softimpact::dem
