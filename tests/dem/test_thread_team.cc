// The team of threads that runs a system's steps: every member once per call, the barrier
// orders what members write, errors reach the caller, and a team that slept wakes up.
#include "dem/thread_team.h"

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

using namespace softimpact::dem;

TEST(ThreadTeam, EveryMemberRunsOncePerCallTheFirstOnTheCaller) {
  for (int size : {1, 2, 3}) {
    ThreadTeam team(size);
    std::vector<std::atomic<int>> runs(size);
    std::thread::id first;
    const int calls = 2000;
    for (int k = 0; k < calls; ++k)
      team.run([&](int m) {
        runs[m].fetch_add(1);
        if (m == 0)
          first = std::this_thread::get_id();
      });
    for (int m = 0; m < size; ++m)
      EXPECT_EQ(runs[m].load(), calls) << "member " << m << " of " << size;
    EXPECT_EQ(first, std::this_thread::get_id());
  }
}

TEST(ThreadTeam, BarrierShowsEveryMembersWritesToEveryMember) {
  // Each member writes its slot, then after the barrier sums all slots: every member must
  // see every write of that round, for many rounds in one call and over many calls.
  const int size = 3;
  ThreadTeam team(size);
  std::vector<long> slot(size, 0);
  std::vector<long> seen(size, 0);
  for (int call = 0; call < 200; ++call)
    team.run([&](int m) {
      for (long round = 1; round <= 20; ++round) {
        slot[m] = round * (m + 1);
        team.barrier();
        long sum = 0;
        for (long v : slot)
          sum += v;
        seen[m] += sum == round * (1 + 2 + 3);
        team.barrier(); // nobody writes the next round before all have read this one
      }
    });
  for (int m = 0; m < size; ++m)
    EXPECT_EQ(seen[m], 200 * 20) << "member " << m;
}

TEST(ThreadTeam, AnErrorOfAMemberReachesTheCallerAndTheTeamGoesOn) {
  ThreadTeam team(2);
  EXPECT_THROW(team.run([](int m) {
    if (m == 1)
      throw std::runtime_error("member 1 failed");
  }),
               std::runtime_error);
  std::atomic<int> runs{0};
  team.run([&](int) { runs.fetch_add(1); });
  EXPECT_EQ(runs.load(), 2);
}

TEST(ThreadTeam, AMemberThatFailsBeforeABarrierDoesNotHangTheOthers) {
  // The others wait at the barrier for a member that will never come: they must leave, and
  // the caller get the error, whichever member failed.
  for (int failing : {0, 1, 2}) {
    ThreadTeam team(3);
    std::atomic<int> after{0};
    EXPECT_THROW(team.run([&](int m) {
      if (m == failing)
        throw std::runtime_error("member failed");
      team.barrier();
      after.fetch_add(1); // not reached: nobody passes a barrier a member missed
    }),
                 std::runtime_error);
    EXPECT_EQ(after.load(), 0);
    // The team goes on, barriers included.
    std::atomic<int> runs{0};
    team.run([&](int) {
      team.barrier();
      runs.fetch_add(1);
    });
    EXPECT_EQ(runs.load(), 3);
  }
}

TEST(ThreadTeam, WakesUpAfterSleeping) {
  // A member sleeps after some 200 µs without work; the next call must still run it.
  ThreadTeam team(2);
  std::atomic<int> runs{0};
  for (int k = 0; k < 5; ++k) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
    team.run([&](int) { runs.fetch_add(1); });
  }
  EXPECT_EQ(runs.load(), 10);
}

TEST(ThreadTeam, RefusesAnEmptyTeam) {
  EXPECT_THROW(ThreadTeam(0), std::invalid_argument);
}
