// The team runs every member once per run, its barrier holds the members together, an exception
// of any member reaches the caller, and share() cuts a range into contiguous, covering pieces.
#include "core/team.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <stdexcept>
#include <vector>

using namespace vibrochute;

TEST(Team, ShareCoversTheRangeInOrderWithoutOverlap) {
  for (std::size_t n : {0u, 1u, 7u, 8u, 1000u, 1001u})
    for (int size = 1; size <= 5; ++size) {
      std::size_t next = 0;
      for (int t = 0; t < size; ++t) {
        const Range r = share(n, t, size);
        EXPECT_EQ(r.begin, next) << "n " << n << " size " << size << " member " << t;
        EXPECT_LE(r.begin, r.end);
        EXPECT_LE(r.end - r.begin, n / static_cast<std::size_t>(size) + 1);
        next = r.end;
      }
      EXPECT_EQ(next, n);
    }
}

TEST(Team, EveryMemberRunsOncePerRunAndTheBarrierHolds) {
  for (int size : {1, 2, 3, 4}) {
    Team team(size);
    std::vector<int> calls(static_cast<std::size_t>(size), 0);
    std::vector<int> phase_one(static_cast<std::size_t>(size), 0);
    std::atomic<int> failures{0};
    for (int run = 0; run < 2000; ++run) {
      team.run([&](int t) {
        ++calls[static_cast<std::size_t>(t)];
        phase_one[static_cast<std::size_t>(t)] = run;
        team.sync();
        // After the barrier every member has written this run's phase one.
        for (int u = 0; u < size; ++u)
          if (phase_one[static_cast<std::size_t>(u)] != run) ++failures;
        team.sync();
      });
    }
    for (int c : calls) EXPECT_EQ(c, 2000) << "team of " << size;
    EXPECT_EQ(failures.load(), 0) << "a member passed the barrier early, team of " << size;
    EXPECT_EQ(team.runs(), size == 1 ? 0u : 2000u);
  }
}

TEST(Team, AnExceptionOfAMemberReachesTheCallerAndTheTeamGoesOn) {
  Team team(3);
  EXPECT_THROW(team.run([](int t) {
    if (t == 2) throw std::runtime_error("member 2 failed");
  }),
               std::runtime_error);
  int sum = 0;
  std::vector<int> seen(3, 0);
  team.run([&](int t) { seen[static_cast<std::size_t>(t)] = t + 1; });
  for (int v : seen) sum += v;
  EXPECT_EQ(sum, 6);
}

TEST(Team, ImpossibleSizesAreRefused) {
  EXPECT_THROW(Team(0), std::invalid_argument);
  EXPECT_THROW(Team(-3), std::invalid_argument);
}
