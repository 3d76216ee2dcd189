// SPDX-License-Identifier: MIT
// `feed_run.until: stationary` through the binary (tests/data/cases/tiny_screw.yaml at 1200 rpm, 0.05 s a
// revolution): the run opens its window once the revolutions before it are steady and stops once the
// window is steady and precise, well before its limit; with a target it cannot reach it runs to the limit
// and says so; a run stopped part way and restarted stops at the same step with the same answers, bit for
// bit (the revolutions are in the checkpoint).
#include <gtest/gtest.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <string>

#include "granutherm/io/json.hpp"
#include "support/feed_summary.hpp"
#include "support/run_binary.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw.yaml";
const std::string kFast =
    "--set 'screw.speed=1200 rpm' --set 'feed_run.until=stationary' --set 'feed_run.measure_after=50 ms' "
    "--set 'output.frame_interval=100 ms' --set 'feed_run.stationarity.throughput_std_error=0.1' ";
// the tiny machine's drive power jumps when a granule jams at the flight (a few revolutions in ten)
const std::string kReachable = kFast + "--set 'feed_run.stationarity.drive_power_std_error=0.5' ";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gt_test_until_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

gt::test::Result run(const fs::path& out, const std::string& extra) {
  return gt::test::run_granutherm("run " + kCase + " -o " + out.string() + " -j 1 " + extra);
}

gt::io::Json summary(const fs::path& out) {
  return gt::io::read_json_file(out / "summary.json");
}

}  // namespace

TEST(UntilStationary, StopsWhenTheWindowIsSteadyAndPrecise) {
  const fs::path out = scratch("stops");
  const gt::test::Result r = run(out, kReachable + "--set 'feed_run.duration=2 s'");
  ASSERT_EQ(r.code, 0) << r.output;
  const gt::io::Json s = summary(out);
  const auto& b = s.at("stationarity");
  EXPECT_TRUE(b.at("stationary").as_bool());
  EXPECT_EQ(b.at("ended_by").as_string(), "stationary");
  EXPECT_EQ(b.at("window_opened_by").as_string().rfind("steady", 0), 0u);
  EXPECT_TRUE(b.at("before_window").at("steady").as_bool());
  for (const auto& k : b.at("criteria").as_array()) EXPECT_TRUE(k.at("pass").as_bool()) << k.dump();
  const long long n = b.at("revolutions_in_window").as_int();
  EXPECT_GE(n, 4);
  // it stopped at the end of a revolution, long before the limit, its window whole revolutions
  const double t = s.at("simulated_time_s").as_double(),
               window = s.at("feed_section").at("window_s").as_double();
  EXPECT_LT(t, 1.5);
  EXPECT_NEAR(b.at("judged_to_s").as_double(), t, 1e-9);
  EXPECT_NEAR(b.at("judged_from_s").as_double(), s.at("feed_section").at("measure_after_s").as_double(),
              1e-9);
  EXPECT_NEAR(window, static_cast<double>(n) * 0.05, 1e-5);
  // the answer and the revolutions' mean agree (equal revolutions), and its standard error meets the target
  const double se = s.at("throughput_std_error_kg_per_h").as_double(),
               m = s.at("throughput_kg_per_h").as_double();
  EXPECT_GT(m, 0.0);
  EXPECT_LE(se / m, 0.1 * (1 + 0.01));
  double mean = 0.0;
  const auto& revs = b.at("revolutions").as_array();
  for (size_t k = revs.size() - static_cast<size_t>(n); k < revs.size(); ++k)
    mean += revs[k].at("throughput_kg_per_h").as_double() / static_cast<double>(n);
  EXPECT_NEAR(mean, m, 1e-3 * m);
  EXPECT_TRUE(s.contains("drive_power_std_error_W"));
  EXPECT_NE(r.output.find("steady state              reached"), std::string::npos) << r.output;
  fs::remove_all(out);
}

TEST(UntilStationary, AtTheLimitSaysItDidNotReachSteadyState) {
  const fs::path out = scratch("limit");
  const gt::test::Result r = run(
      out,
      kFast + "--set 'feed_run.stationarity.drive_power_std_error=0.001' --set 'feed_run.duration=0.5 s'");
  ASSERT_EQ(r.code, 0) << r.output;
  const gt::io::Json s = summary(out);
  const auto& b = s.at("stationarity");
  EXPECT_FALSE(b.at("stationary").as_bool());
  EXPECT_EQ(b.at("ended_by").as_string(), "limit");
  EXPECT_NEAR(s.at("simulated_time_s").as_double(), 0.5, 1e-5);
  EXPECT_NE(r.output.find("NOT REACHED: the run ended at its limit"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("std_error_drive_power"), std::string::npos) << r.output;
  fs::remove_all(out);
}

TEST(UntilStationary, ContinuesBitIdenticallyAcrossARestart) {
  const fs::path straight = scratch("straight"), part = scratch("part");
  ASSERT_EQ(run(straight, kReachable + "-q --set 'feed_run.duration=2 s'").code, 0);
  ASSERT_EQ(summary(straight).at("stationarity").at("ended_by").as_string(), "stationary");
  // the part run ends at its limit inside the window (opened steady at 0.45 s, when 0.25 s, more than the
  // least window, were left: a window opened because the limit was near would be another run), then
  // continues to the answer
  const gt::test::Result p = run(part, kReachable + "-q --set 'feed_run.duration=0.7 s'");
  ASSERT_EQ(p.code, 0) << p.output;
  const gt::test::Result c = run(
      part, kReachable + "-q --set 'feed_run.duration=2 s' --restart " + (part / "checkpoint.bin").string());
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_EQ(summary(straight).at("simulated_time_s").as_double(),
            summary(part).at("simulated_time_s").as_double());
  EXPECT_EQ(gt::test::comparable_summary(straight, false), gt::test::comparable_summary(part, false));
  fs::remove_all(straight), fs::remove_all(part);
}
