// SPDX-License-Identifier: MIT
// The threads of a step (dem/thread_choice.hpp and dem/block_balance.hpp): the one-thread fall-back follows
// the probes' times, and the block ranges move toward equal time per thread. Neither changes a result
// (tests/dem/test_system.cpp: the same bits at 1, 2 and 3 threads).
#include <gtest/gtest.h>

#include <vector>

#include "granutherm/dem/block_balance.hpp"
#include "granutherm/dem/thread_choice.hpp"

namespace {

using gt::dem::detail::BlockBalance;
using gt::dem::detail::ThreadChoice;

// Runs `steps` steps; a step with one thread takes t_one seconds, with the cap t_many. Returns the
// threads of each step.
std::vector<int> run(ThreadChoice& c, int cap, long long steps, double t_one, double t_many) {
  std::vector<int> used;
  for (long long k = 0; k < steps; ++k) {
    const int t = c.threads(cap);
    used.push_back(t);
    c.record(t == 1 ? t_one : t_many);
  }
  return used;
}

TEST(ThreadChoice, FallsBackToOneThreadWhenThatIsFaster) {
  ThreadChoice c;
  const std::vector<int> used = run(c, 2, 10000, 1e-4, 5e-4);  // two threads 5x slower: busy cores
  // the first probe: 64 steps with one thread, 64 with two; then one thread until the next probe
  for (long long k = 0; k < ThreadChoice::kProbe; ++k) EXPECT_EQ(used[k], 1) << k;
  for (long long k = ThreadChoice::kProbe; k < 2 * ThreadChoice::kProbe; ++k) EXPECT_EQ(used[k], 2) << k;
  for (long long k = 2 * ThreadChoice::kProbe; k < 2 * ThreadChoice::kProbe + ThreadChoice::kMinInterval; ++k)
    ASSERT_EQ(used[k], 1) << k;
  EXPECT_EQ(c.chosen(), 1);
  long long two = 0;
  for (int t : used) two += t == 2;
  EXPECT_LT(two, 300);  // the probes only: a few per cent of the steps
}

TEST(ThreadChoice, KeepsTheCapWhenItIsFasterAndProbesLessOften) {
  ThreadChoice c;
  const std::vector<int> used = run(c, 4, 200000, 4e-4, 1.2e-4);
  EXPECT_EQ(c.chosen(), 4);
  long long one = 0;
  for (int t : used) one += t == 1;
  // probes at 0, then after 2000, 4000, 8000, ... steps (the interval doubles while the choice holds)
  EXPECT_LE(one, 7 * ThreadChoice::kProbe);
  EXPECT_GE(one, 4 * ThreadChoice::kProbe);
}

TEST(ThreadChoice, FollowsAChangeOfLoad) {
  ThreadChoice c;
  run(c, 2, 5000, 1e-4, 0.6e-4);
  EXPECT_EQ(c.chosen(), 2);
  run(c, 2, 300000, 1e-4, 4e-4);  // another job takes a core
  EXPECT_EQ(c.chosen(), 1);
  run(c, 2, 300000, 1e-4, 0.6e-4);  // it ended
  EXPECT_EQ(c.chosen(), 2);
  EXPECT_EQ(ThreadChoice().threads(1), 1);
}

TEST(BlockBalance, MovesTheCutTowardEqualTime) {
  BlockBalance b;
  // 100 blocks; the first half costs 3 times as much per block as the second
  double cut = 0.0;
  for (int pass = 0; pass < 30; ++pass) {
    b.prepare(2, 100);
    const int c = b.end(0);
    b.record(0, 3.0 * c);
    b.record(1, 1.0 * (100 - std::min(c, 50)) + 2.0 * std::max(0, 50 - c));
    b.rebalance();
    cut = c;
  }
  // equal time: 3 c = 3 (50 - c) + 50 for c <= 50, i.e. c = 33.3
  EXPECT_NEAR(cut, 33.3, 1.5);
  b.prepare(2, 100);
  EXPECT_EQ(b.begin(0), 0);
  EXPECT_EQ(b.end(1), 100);
  b.prepare(3, 100);  // another thread count: equal shares again
  EXPECT_EQ(b.end(0), 33);
  EXPECT_EQ(b.end(1), 67);
}

}  // namespace
