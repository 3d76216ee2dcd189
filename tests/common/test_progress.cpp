// SPDX-License-Identifier: MIT
// The progress line's ETA: from the rate since the first update, so that a run restarted at t = 2.6 s of
// 12 s does not read as nearly done.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <thread>

#include "granutherm/common/progress.hpp"

namespace {

TEST(Progress, EtaCountsFromTheFirstUpdateNotFromZero) {
  std::FILE* sink = std::tmpfile();
  ASSERT_NE(sink, nullptr);
  gt::Progress p(12.0, 1e9, sink, true);
  EXPECT_LT(p.eta_s(2.6), 0.0);  // no update yet: unknown
  const auto t0 = std::chrono::steady_clock::now();
  p.update(2.6, "restarted");
  std::this_thread::sleep_for(std::chrono::milliseconds(60));
  const double eta = p.eta_s(3.6);  // 1 s of 12 s done since the restart: 8.4 s of it remain
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  EXPECT_GT(eta, 8.4 * 0.055);  // at least 8.4 x the sleep (counting from 0 would give 8.4/3.6 of it)
  EXPECT_LT(eta, 8.4 * wall * 1.01);
  std::fclose(sink);
}

TEST(Progress, DurationsReadInHoursMinutesSeconds) {
  EXPECT_EQ(gt::format_duration(12.4), "12 s");
  EXPECT_EQ(gt::format_duration(200), "3 min 20 s");
  EXPECT_EQ(gt::format_duration(3720), "1 h 02 min");
  EXPECT_EQ(gt::format_duration(-1), "?");
}

}  // namespace
