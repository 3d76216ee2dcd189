// SPDX-License-Identifier: MIT
// The steady-state judgement of feed runs (feed/stationarity.hpp) against hand-computed values: Student's
// t quantiles, the batch-means standard error with and without the lag-1 correction, the least-squares
// trend and its standard error, the mass balance, the ratio estimator of the specific drive power.
#include "granutherm/feed/stationarity.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

namespace {

using gt::feed::Revolution;

const gt::feed::Criterion& criterion(const gt::feed::StationarityVerdict& v, const std::string& name) {
  for (const auto& c : v.criteria)
    if (c.name == name) return c;
  throw std::runtime_error("no criterion " + name);
}

// n revolutions of 0.2 s with throughput m(k) [kg/s], hold-up h(k) at the end, torque T(k), power P(k)
template <class M, class H, class T, class P>
std::vector<Revolution> revolutions(int n, M m, H h, T torque, P power) {
  std::vector<Revolution> r;
  for (int k = 0; k < n; ++k)
    r.push_back({.t_start = 0.2 * k,
                 .t_end = 0.2 * (k + 1),
                 .mass_out = m(k) * 0.2,
                 .holdup_start = k ? h(k - 1) : h(-1),
                 .holdup_end = h(k),
                 .torque = torque(k),
                 .drive_work = power(k) * 0.2,
                 .outlet_force = 10.0,
                 .plate_opening = 0.0});
  return r;
}

}  // namespace

TEST(Stationarity, StudentQuantilesMatchTheTable) {
  EXPECT_DOUBLE_EQ(gt::feed::student_t95(1), 12.706);
  EXPECT_DOUBLE_EQ(gt::feed::student_t95(10), 2.228);
  EXPECT_DOUBLE_EQ(gt::feed::student_t95(30), 2.042);
  EXPECT_NEAR(gt::feed::student_t95(60), 2.000, 1e-3);   // tables: 2.000
  EXPECT_NEAR(gt::feed::student_t95(120), 1.980, 1e-3);  // tables: 1.980
  EXPECT_TRUE(std::isinf(gt::feed::student_t95(0)));
}

TEST(Stationarity, BatchMeansStandardError) {
  // anti-correlated batches, n = 6: s^2 = 6/5, r1 = -5/6, r2 = 4/6, bandwidth M = floor(4 (0.06)^(2/9)) = 2;
  // Newey-West f = 1 + 2 (2/3 r1 + 1/3 r2) = 1/3, se = sqrt(1.2 f / 6)
  const gt::feed::WindowMean a = gt::feed::batch_mean({1, 3, 1, 3, 1, 3});
  EXPECT_DOUBLE_EQ(a.mean, 2.0);
  EXPECT_NEAR(a.std_error, std::sqrt(1.2 / 3.0 / 6.0), 1e-15);
  // n = 4, M = 1: f = 1 + r1 = 1/4 with r1 = -3/4, exactly the floor: se = sqrt(4/3 / 4 / 4)
  EXPECT_NEAR(gt::feed::batch_mean({1, 3, 1, 3}).std_error, std::sqrt(1.0 / 12.0), 1e-15);
  // a stronger alternation would go below it: 1 4 0 3, deviations -1 2 -2 1, r1 = -8/10, M = 1:
  // f = 1 + r1 = 0.2, held at 1/4: se = sqrt(10/3 / 4 / 4)
  EXPECT_NEAR(gt::feed::batch_mean({1, 4, 0, 3}).std_error, std::sqrt(10.0 / 48.0), 1e-15);
  // positively correlated: r1 = 1.25/5, s^2 = 5/3; AR(1) (1 + r1)/(1 - r1) = 5/3 exceeds Newey-West's
  // 1 + r1 = 1.25: se^2 = s^2 5/3 / 4 = (5/3)^2 / 4
  const gt::feed::WindowMean b = gt::feed::batch_mean({1, 2, 3, 4});
  EXPECT_NEAR(b.std_error, 5.0 / 6.0, 1e-15);
  EXPECT_TRUE(std::isinf(gt::feed::batch_mean({7.0}).std_error));
  EXPECT_TRUE(std::isinf(gt::feed::batch_mean({}).std_error));
}

TEST(Stationarity, TrendAndItsStandardError) {
  // x = 0 2 1 3: b = 4/5, residuals -0.3 0.9 -0.9 0.3, se = sqrt(1.8 / 2 / 5)
  const gt::feed::Slope s = gt::feed::trend({0, 2, 1, 3});
  EXPECT_NEAR(s.slope, 0.8, 1e-15);
  EXPECT_NEAR(s.std_error, std::sqrt(0.18), 1e-15);
  const gt::feed::Slope exact = gt::feed::trend({1, 3, 5, 7, 9});
  EXPECT_NEAR(exact.slope, 2.0, 1e-15);
  EXPECT_NEAR(exact.std_error, 0.0, 1e-15);
  EXPECT_TRUE(std::isinf(gt::feed::trend({1, 2}).std_error));
}

TEST(Stationarity, SteadyNoisyWindowPassesAndIsPrecise) {
  // throughput 10 g/s +- 1 %, alternating; hold-up constant; torque and power constant
  auto m = [](int k) { return 0.010 * (k % 2 ? 1.01 : 0.99); };
  const auto r = revolutions(
      8, m, [](int) { return 0.5; }, [](int) { return 5.0; }, [](int) { return 150.0; });
  const gt::feed::StationarityVerdict v = gt::feed::judge(r, 0, r.size(), {}, false);
  EXPECT_TRUE(v.steady);
  EXPECT_TRUE(v.precise);
  EXPECT_EQ(v.revolutions, 8);
  EXPECT_NEAR(v.throughput.mean, 0.010, 1e-15);
  EXPECT_NEAR(criterion(v, "holdup_change").value, 0.0, 1e-15);
  // P constant while m alternates: P/m carries the relative error of m (delta method)
  EXPECT_NEAR(v.specific_drive_power.mean, 150.0 / 0.010, 1e-6);
  EXPECT_GT(v.specific_drive_power.std_error, 0.0);
  EXPECT_NEAR(v.specific_drive_power.relative(), v.throughput.relative(), 1e-12);
}

TEST(Stationarity, GrowingHoldUpFailsTheMassBalance) {
  // the quickstart of issue 19: the hold-up grows by 31 % of the outflow over the window
  const double out = 0.010 * 0.2 * 8;  // kg in 8 revolutions
  const auto r = revolutions(
      8, [](int) { return 0.010; }, [&](int k) { return 0.5 + 0.31 * out * (k + 1) / 8.0; },
      [](int) { return 5.0; }, [](int) { return 150.0; });
  const gt::feed::StationarityVerdict v = gt::feed::judge(r, 0, r.size(), {}, false);
  EXPECT_NEAR(criterion(v, "holdup_change").value, 0.31, 1e-12);
  EXPECT_FALSE(criterion(v, "holdup_change").pass);
  EXPECT_TRUE(criterion(v, "holdup_change_per_revolution").pass);  // 0.31*0.016/8/0.5 = 0.12 % per rev
  EXPECT_FALSE(v.steady);
}

TEST(Stationarity, RisingTorqueFailsItsTrendTest) {
  auto noise = [](int k) { return (k % 3 - 1) * 0.02; };
  const auto r = revolutions(
      8, [](int) { return 0.010; }, [](int) { return 0.5; }, [&](int k) { return 5.0 + 0.2 * k + noise(k); },
      [](int) { return 150.0; });
  const gt::feed::StationarityVerdict v = gt::feed::judge(r, 0, r.size(), {}, false);
  EXPECT_FALSE(criterion(v, "trend_torque_Nm").pass);
  EXPECT_NEAR(criterion(v, "trend_torque_Nm").value, 0.2 * 7, 0.1);
  EXPECT_TRUE(criterion(v, "trend_throughput_kg_per_s").pass);
  EXPECT_FALSE(v.steady);
}

TEST(Stationarity, NothingLeavingIsNeverSteady) {
  const auto r = revolutions(
      6, [](int) { return 0.0; }, [](int) { return 0.5; }, [](int) { return 5.0; }, [](int) { return 1.0; });
  const gt::feed::StationarityVerdict v = gt::feed::judge(r, 0, r.size(), {}, false);
  EXPECT_TRUE(std::isinf(criterion(v, "holdup_change").value));
  EXPECT_FALSE(v.steady);
  EXPECT_FALSE(v.precise);
}

TEST(Stationarity, FewerThanThreeRevolutionsAreNeverSteadyAndStayFinite) {
  for (int n : {1, 2}) {
    const auto r = revolutions(
        n, [](int) { return 0.01; }, [](int) { return 0.5; }, [](int) { return 5.0; },
        [](int) { return 1.0; });
    const gt::feed::StationarityVerdict v = gt::feed::judge(r, 0, r.size(), {}, true);
    EXPECT_FALSE(v.steady) << n;
    for (const auto& c : v.criteria) EXPECT_TRUE(std::isfinite(c.limit)) << c.name << " " << n;
    EXPECT_FALSE(criterion(v, "trend_torque_Nm").pass);
  }
}
