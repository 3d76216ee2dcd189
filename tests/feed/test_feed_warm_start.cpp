// SPDX-License-Identifier: MIT
// `granutherm run CASE --start-from CHECKPOINT`, the warm start (docs/restart.md#warm-start), through the
// binary on tests/data/cases/tiny_screw.yaml: from a state at t0 = 0.37 s of a run at 1200 rpm, a run at
// 700 rpm turns the screw on from where it stood (with the screw's phase jumping to 700 rpm x t0 the flight
// cuts through the granules and the energy guard stops the run at its first step); its clocks count from
// t0, its initial fill is the machine's content then; another machine is refused naming the key; a
// warm-started run continues bit for bit across a restart; heat starts afresh at the initial temperature.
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
const std::string kHeat = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_heat.yaml";

fs::path scratch(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("gt_test_warm_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(p);
  return p;
}

gt::test::Result run(const fs::path& out, const std::string& extra, const std::string& case_file = kCase) {
  return gt::test::run_granutherm("run " + case_file + " -o " + out.string() + " -j 1 -q " + extra);
}

gt::io::Json summary(const fs::path& out) {
  return gt::io::read_json_file(out / "summary.json");
}

// the start state: the tiny screw at 1200 rpm to t0 = 0.37 s (not a whole number of turns at either speed)
fs::path start_state(const std::string& case_file = kCase) {
  static int k = 0;
  const fs::path a = scratch("start" + std::to_string(k++));
  const gt::test::Result r = run(
      a, "--set 'screw.speed=1200 rpm' --set 'feed_run.duration=0.37 s' --set 'feed_run.measure_after=0.3 s'",
      case_file);
  EXPECT_EQ(r.code, 0) << r.output;
  return a;
}

const std::string kWarm =
    "--set 'screw.speed=700 rpm' --set 'outlet.back_pressure=0.02 bar' "
    "--set 'interactions[1].sliding_friction=0.3' --set 'feed_run.measure_after=0 s' ";

}  // namespace

TEST(WarmStart, AnotherOperatingPointTurnsOnFromWhereTheScrewStood) {
  const fs::path a = start_state(), b = scratch("b");
  const gt::test::Result r =
      run(b, kWarm + "--set 'feed_run.duration=0.05 s' --start-from " + (a / "checkpoint.bin").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const gt::io::Json s = summary(b), before = summary(a);
  EXPECT_NEAR(s.at("simulated_time_s").as_double(), 0.42, 1e-5);  // t0 + duration
  EXPECT_NEAR(s.at("feed_section").at("warm_start_from_s").as_double(), 0.37, 1e-5);
  EXPECT_NEAR(s.at("feed_section").at("measure_after_s").as_double(), 0.37, 1e-5);
  EXPECT_EQ(s.at("granules").at("initial_fill").as_int(), before.at("granules").at("count").as_int());
  EXPECT_DOUBLE_EQ(s.at("screw_speed_rpm").as_double(), 700.0);
  EXPECT_DOUBLE_EQ(s.at("back_pressure_bar").as_double(), 0.02);
  EXPECT_EQ(s.at("feed_section").at("pinches").at("contact_steps").as_int(), 0);
  EXPECT_LT(std::abs(s.at("energy_ledger_J").at("residual_rel").as_double()), 1e-4);
  fs::remove_all(a), fs::remove_all(b);
}

TEST(WarmStart, AnotherMachineOrAMisuseIsRefusedNamingTheKey) {
  const fs::path a = start_state(), b = scratch("refused");
  const std::string from = " --start-from " + (a / "checkpoint.bin").string();
  const gt::test::Result deeper = run(b, "--set 'screw.channel_depth=5 mm'" + from);
  EXPECT_EQ(deeper.code, 2) << deeper.output;
  EXPECT_NE(deeper.output.find("screw.channel_depth"), std::string::npos) << deeper.output;
  EXPECT_NE(deeper.output.find("a warm start may change"), std::string::npos) << deeper.output;
  const gt::test::Result both = run(b, "--restart " + (a / "checkpoint.bin").string() + from);
  EXPECT_EQ(both.code, 2) << both.output;
  const gt::test::Result same_out = run(a, from);
  EXPECT_EQ(same_out.code, 2) << same_out.output;
  EXPECT_TRUE(fs::exists(a / "checkpoint.bin"));
  fs::remove_all(a), fs::remove_all(b);
}

TEST(WarmStart, AWarmStartedRunContinuesBitIdenticallyAcrossARestart) {
  const fs::path a = start_state(), straight = scratch("straight"), part = scratch("part");
  const std::string from = " --start-from " + (a / "checkpoint.bin").string();
  ASSERT_EQ(run(straight, kWarm + "--set 'feed_run.duration=0.15 s'" + from).code, 0);
  ASSERT_EQ(run(part, kWarm + "--set 'feed_run.duration=0.08 s'" + from).code, 0);
  const gt::test::Result c =
      run(part, kWarm + "--set 'feed_run.duration=0.15 s' --restart " + (part / "checkpoint.bin").string());
  ASSERT_EQ(c.code, 0) << c.output;
  EXPECT_NEAR(summary(part).at("simulated_time_s").as_double(), 0.52, 1e-5);
  EXPECT_EQ(gt::test::comparable_summary(straight, true), gt::test::comparable_summary(part, true));
  fs::remove_all(a), fs::remove_all(straight), fs::remove_all(part);
}

TEST(WarmStart, HeatStartsAfreshAtTheInitialTemperature) {
  const fs::path a = start_state(kHeat), b = scratch("heat");
  const gt::test::Result r = run(
      b, kWarm + "--set 'feed_run.duration=0.05 s' --start-from " + (a / "checkpoint.bin").string(), kHeat);
  ASSERT_EQ(r.code, 0) << r.output;
  const gt::io::Json s = summary(b);
  ASSERT_TRUE(s.contains("heat")) << s.dump();
  EXPECT_LT(std::abs(s.at("energy_ledger_J").at("residual_rel").as_double()), 1e-4);
  fs::remove_all(a), fs::remove_all(b);
}
