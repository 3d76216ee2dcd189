// SPDX-License-Identifier: MIT
// `granutherm run` on a tiny feed section (tests/data/cases/tiny_screw.yaml, 4 mm granules, 0.2 s):
// it conveys with barrel friction and conveys nothing with a frictionless barrel (the plug turns with the
// screw: block-flow theory's stall); the machine's energy ledger closes over the measurement window with
// granules inserted, pushed back by the outlet zone and removed; both power splits sum to the dissipation;
// the torque-based and ledger-based drive powers agree; the outlet log lists every granule that left; bad
// feed-section input is refused with the key named.
#include <gtest/gtest.h>

#include <unistd.h>
#include "support/run_binary.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>

#include "granutherm/io/json.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw.yaml";

fs::path path_of(const std::string& name) {
  return fs::temp_directory_path() / ("gt_test_feed_" + name + "_" + std::to_string(getpid()));
}
fs::path scratch(const std::string& name) {
  fs::remove_all(path_of(name));
  return path_of(name);
}

gt::io::Json run_ok(const std::string& name, const std::string& extra = "") {
  const fs::path out = scratch(name);
  const gt::test::Result r =
      gt::test::run_granutherm("run " + kCase + " -o " + out.string() + " -j 1 -q " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  return gt::io::read_json_file(out / "summary.json");
}

double sum_of(const gt::io::Json& o) {
  double s = 0.0;
  for (const auto& [k, v] : o.as_object()) s += v.as_double();
  return s;
}

}  // namespace

TEST(FeedRun, ConveysWithBarrelFrictionAndNotWithoutItLedgerCloses) {
  const gt::io::Json s = run_ok("friction");
  // DESIGN.md §5 keys of a feed-section run
  for (const char* k :
       {"screw_speed_rpm", "back_pressure_bar", "screw_diameter_m", "time_step_s", "pi_N", "simulated_time_s",
        "granules", "throughput_kg_per_h", "torque_Nm", "drive_power_W", "specific_drive_power_J_per_g",
        "power_by_partner_W", "power_by_mechanism_W", "power_estimator_W", "energy_ledger_J"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_GT(s.at("throughput_kg_per_h").as_double(), 1.0);
  EXPECT_GE(s.at("granules").at("left").as_int(), 3);
  EXPECT_GT(s.at("granules").at("inserted").as_int(), 0);
  const auto& l = s.at("energy_ledger_J");
  EXPECT_LT(std::abs(l.at("residual_rel").as_double()), 1e-3) << l.dump();  // issue: 1 % over a window
  // Both splits sum to the total dissipation (DESIGN.md §5), each by itself.
  const double window = s.at("feed_section").at("window_s").as_double();
  const double diss = l.at("dissipated").as_double() / window;
  EXPECT_NEAR(sum_of(s.at("power_by_partner_W")), diss, 1e-9 * std::abs(diss) + 1e-12);
  EXPECT_NEAR(sum_of(s.at("power_by_mechanism_W")), diss, 1e-9 * std::abs(diss) + 1e-12);
  // The per-segment split adds up to the window's split by partner (the same contacts, binned by z).
  double seg_total = 0.0;
  for (const auto& g : s.at("feed_section").at("segments").as_array())
    seg_total += sum_of(g.at("power_by_partner_W"));
  EXPECT_NEAR(seg_total, diss, 0.02 * std::abs(diss));
  // Drive power: time-averaged torque x omega against the exact (trapezoid) work of the screw walls.
  EXPECT_NEAR(s.at("drive_power_from_torque_W").as_double(), s.at("drive_power_W").as_double(),
              0.01 * s.at("drive_power_W").as_double());

  // The outlet log: one row per granule that left.
  std::ifstream csv(path_of("friction") / "outlet_granules.csv");
  ASSERT_TRUE(csv.good());
  std::string line;
  int rows = -1;  // header
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, s.at("granules").at("left").as_int());

  // Frictionless barrel (and hopper and end plate: the same material pair): nothing conveys.
  const gt::io::Json f = run_ok("frictionless", "--set 'interactions[1].sliding_friction=0'");
  EXPECT_EQ(f.at("throughput_kg_per_h").as_double(), 0.0);
  EXPECT_LT(std::abs(f.at("energy_ledger_J").at("residual_rel").as_double()), 1e-3);
  EXPECT_LT(f.at("drive_power_W").as_double(), 0.5 * s.at("drive_power_W").as_double());
}

TEST(FeedRun, BadFeedInputIsRefusedWithTheKey) {
  const fs::path out = scratch("bad");
  auto refused = [&](const std::string& set, const std::string& key) {
    const gt::test::Result r =
        gt::test::run_granutherm("run " + kCase + " -o " + out.string() + " -q " + set);
    EXPECT_EQ(r.code, 2) << set << "\n" << r.output;
    EXPECT_NE(r.output.find(key), std::string::npos) << set << "\n" << r.output;
  };
  refused("--set outlet.zone_length='40 mm'", "outlet.zone_length");
  refused("--set hopper.fill_level='20 mm'", "hopper.fill_level");
  refused("--set feed_run.measure_after='1 s'", "feed_run.measure_after");
  refused("--set granules.shape=cylinder --set granules.length_ratio=1", "granules.shape");
}

// A fresh run into a folder with an earlier run's answers removes them first: a run that then fails
// (exit 3) leaves no summary or checkpoint that looks like its own.
TEST(FeedRun, AFailedRunLeavesNoEarlierAnswersBehind) {
  const fs::path out = scratch("stale");
  fs::create_directories(out);
  for (const char* f : {"summary.json", "checkpoint.bin", "outlet_granules.csv"})
    std::ofstream(out / f) << "old";
  const gt::test::Result r = gt::test::run_granutherm(
      "run " + kCase + " -o " + out.string() + " -j 1 -q --set numerics.dem.max_overlap_fraction=0.001");
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_FALSE(fs::exists(out / "summary.json"));
  EXPECT_FALSE(fs::exists(out / "outlet_granules.csv"));
  if (fs::exists(out / "checkpoint.bin")) {  // only one the failing run wrote itself
    std::ifstream in(out / "checkpoint.bin");
    std::string head(3, '\0');
    in.read(head.data(), 3);
    EXPECT_NE(head, "old");
  }
}
