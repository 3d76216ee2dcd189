// SPDX-License-Identifier: MIT
// `granutherm run` on a tiny feed section (tests/data/cases/tiny_screw.yaml, 4 mm granules, 0.2 s):
// it conveys with barrel friction and conveys nothing with a frictionless barrel (the plug turns with the
// screw: block-flow theory's stall); the machine's energy ledger closes over the measurement window with
// granules inserted, pushed back by the outlet zone and removed; both power splits sum to the dissipation;
// the torque-based and ledger-based drive powers agree; the outlet log lists every granule that left; bad
// feed-section input is refused with the key named. The same machine with multi-sphere cylinder pellets
// (tests/data/cases/tiny_screw_pellets.yaml) conveys and its ledger closes.
#include <gtest/gtest.h>

#include <unistd.h>
#include "support/run_binary.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>

#include "granutherm/io/json.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw.yaml";
const std::string kPellets = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_pellets.yaml";
const std::string kPlate = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_plate.yaml";

fs::path path_of(const std::string& name) {
  return fs::temp_directory_path() / ("gt_test_feed_" + name + "_" + std::to_string(getpid()));
}
fs::path scratch(const std::string& name) {
  fs::remove_all(path_of(name));
  return path_of(name);
}

gt::io::Json run_ok(const std::string& name, const std::string& extra = "",
                    const std::string& case_file = kCase) {
  const fs::path out = scratch(name);
  const gt::test::Result r =
      gt::test::run_granutherm("run " + case_file + " -o " + out.string() + " -j 1 -q " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  return gt::io::read_json_file(out / "summary.json");
}

int outlet_rows(const std::string& name) {
  std::ifstream csv(path_of(name) / "outlet_granules.csv");
  EXPECT_TRUE(csv.good());
  std::string line;
  int rows = -1;  // header
  while (std::getline(csv, line)) ++rows;
  return rows;
}

double sum_of(const gt::io::Json& o) {
  double s = 0.0;
  for (const auto& [k, v] : o.as_object()) s += v.as_double();
  return s;
}

}  // namespace

TEST(FeedRun, ConveysWithBarrelFrictionAndNotWithoutItLedgerCloses) {
  const gt::io::Json s = run_ok("friction");
  // docs/design.md#summary-keys of a feed-section run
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
  // Both splits sum to the total dissipation (docs/design.md#summary-keys), each by itself.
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
  EXPECT_EQ(outlet_rows("friction"), s.at("granules").at("left").as_int());
  // The rolling indicator: a mean |omega| of the granules, above zero and below that of a granule rolling on
  // the barrel without slip at the full surface speed, omega_screw R_b / r (300 rpm, 15.1 mm, 1.9 mm).
  const double spin = s.at("feed_section").at("granule_angular_speed_mean_rad_s").as_double();
  EXPECT_GT(spin, 0.0);
  EXPECT_LT(spin, 2.0 * std::numbers::pi * 5.0 * 15.1 / 1.9);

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
  // pellets: the clearance against the smallest sphere of the template (elliptical, a/b 1.5: 1.3 mm at the
  // tips, where the 1.9 mm spheres would pass)
  refused(
      "--set granules.shape=elliptical_cylinder --set granules.aspect_ratio=1.5 --set "
      "granules.length_ratio=1 "
      "--set 'screw.flight_clearance=1.6 mm'",
      "smallest sphere of a pellet");
}

// Multi-sphere cylinder pellets (L/D 1) in the same machine (tests/data/cases/tiny_screw_pellets.yaml):
// inserted (initial fill, flood feed) as rigid bodies, pushed back by the outlet zone by their centre of
// mass, removed whole when it passes the outlet plane; it conveys, the ledger closes, the outlet log has
// one row per pellet (its first sphere's id, the body's mass), the fill counts pellets.
TEST(FeedRun, PelletsConveyAndTheLedgerCloses) {
  const gt::io::Json s = run_ok("pellets", "", kPellets);
  const auto& g = s.at("granules");
  EXPECT_EQ(g.at("shape").as_string(), "cylinder");
  const auto n = g.at("spheres_per_granule").as_int();
  EXPECT_GE(n, 2);
  EXPECT_GT(g.at("initial_fill").as_int(), 0);
  EXPECT_GT(g.at("inserted").as_int(), 0);
  EXPECT_GE(g.at("left").as_int(), 1);
  EXPECT_GT(s.at("throughput_kg_per_h").as_double(), 0.0);
  const auto& l = s.at("energy_ledger_J");
  EXPECT_LT(std::abs(l.at("residual_rel").as_double()), 1e-3) << l.dump();
  EXPECT_GT(s.at("feed_section").at("outlet_zone_force_mean_N").as_double(), 0.0);
  const double window = s.at("feed_section").at("window_s").as_double();
  const double diss = l.at("dissipated").as_double() / window;
  EXPECT_NEAR(sum_of(s.at("power_by_partner_W")), diss, 1e-9 * std::abs(diss) + 1e-12);
  // solid fraction of pellets (template volume), not of their spheres: a loose channel, below 0.7
  double phi_max = 0.0;
  for (const auto& seg : s.at("feed_section").at("segments").as_array())
    phi_max = std::max(phi_max, seg.at("solid_fraction").as_double());
  EXPECT_GT(phi_max, 0.05);
  EXPECT_LT(phi_max, 0.7);

  // The outlet log: one row per pellet that left, keyed by its first sphere's id, with the body's mass
  // (rho pi d^2 L / 4, d = L = 4 mm within the +-5 % size limits).
  EXPECT_EQ(outlet_rows("pellets"), g.at("left").as_int());
  std::ifstream csv(path_of("pellets") / "outlet_granules.csv");
  std::string line;
  std::getline(csv, line);
  const double m_mean = 1150.0 * std::numbers::pi * 0.004 * 0.004 * 0.004 / 4.0;
  while (std::getline(csv, line)) {
    std::stringstream ss(line);
    std::string id, mass;
    std::getline(ss, id, ',');
    std::getline(ss, mass, ',');
    EXPECT_EQ(std::stoll(id) % n, 0) << line;
    EXPECT_NEAR(std::stod(mass), m_mean, 0.16 * m_mean) << line;
  }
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

// `check` prints the time step the run takes: both come from feed::feed_time_step, which includes every
// wall material the run adds. A hopper of its own steel with a restitution of 0.2 against the granules makes
// the hysteretic spring limit 0.2 pi sqrt(m / (5 R Y / e^2)) (docs/dem.md) the binding one, below 0.2 T_R.
TEST(FeedRun, CheckPrintsTheTimeStepOfTheRunIncludingTheHopperMaterial) {
  std::ifstream in(kCase);
  std::stringstream text;
  text << in.rdbuf();
  std::string yaml = text.str();
  auto replace = [&](const std::string& from, const std::string& to) {
    const size_t at = yaml.find(from);
    ASSERT_NE(at, std::string::npos) << from;
    yaml.replace(at, from.size(), to);
  };
  replace("materials:\n",
          "materials:\n  hopper_steel:\n    density: 7850 kg/m^3\n    shear_modulus: 80 GPa\n"
          "    poisson_ratio: 0.30\n    yield_strength: 800 MPa\n");
  replace("interactions:\n",
          "interactions:\n  - between: [PA6, hopper_steel]\n    restitution: 0.2\n    sliding_friction: 0.4\n"
          "    rolling_friction: 0.01\n");
  replace("hopper:\n  material: barrel_steel", "hopper:\n  material: hopper_steel");
  const fs::path dir = scratch("hopper_step");
  fs::create_directories(dir);
  const fs::path case_file = dir / "case.yaml";
  std::ofstream(case_file) << yaml;

  // expected: the granule material's yield strength (70 MPa) is the smaller one; smallest sphere 1.9 mm
  const double r = 0.5 * 4e-3 * (1.0 - 0.05), rho = 1150.0, y = 70e6, e = 0.2;
  const double m = rho * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double spring = 0.2 * std::numbers::pi * std::sqrt(m / (5.0 * r * y / (e * e)));
  const double rayleigh = std::numbers::pi * r * std::sqrt(rho / 600e6) / (0.1631 * 0.43 + 0.8766);
  ASSERT_LT(spring, 0.2 * rayleigh);

  const gt::test::Result check = gt::test::run_granutherm("check " + case_file.string());
  ASSERT_EQ(check.code, 0) << check.output;
  const size_t at = check.output.find("time step ");
  ASSERT_NE(at, std::string::npos) << check.output;
  std::istringstream line(check.output.substr(at + 10));
  double printed = 0.0;
  line >> printed;
  EXPECT_NEAR(printed, spring, 1e-3 * spring) << check.output.substr(at, 120);
  EXPECT_NE(check.output.find("limited by spring"), std::string::npos);

  const gt::io::Json s =
      run_ok("hopper_step_run", "--set feed_run.duration='5 ms' --set feed_run.measure_after='2 ms'",
             case_file.string());
  EXPECT_NEAR(s.at("time_step_s").as_double(), spring, 1e-12 * spring);
}

// outlet.zone_force: full (the seed's force field taken literally): the granules in the zone share exactly
// p x A at every step, so the window's mean zone force is the set force (the tiny case's zone is never empty
// in its window); the default (limited) applies less while the zone is loose. The ledger closes either way.
TEST(FeedRun, FullZoneForceAppliesTheSetForce) {
  const gt::io::Json full = run_ok("zone_full", "--set outlet.zone_force=full");
  const auto& f = full.at("feed_section");
  const double set = f.at("outlet_zone_force_set_N").as_double();
  EXPECT_NEAR(f.at("outlet_zone_force_mean_N").as_double(), set, 1e-9 * set);
  EXPECT_LT(std::abs(full.at("energy_ledger_J").at("residual").as_double()),
            1e-3 * full.at("energy_ledger_J").at("drive_work").as_double());
  const gt::io::Json limited = run_ok("zone_limited");
  EXPECT_LT(limited.at("feed_section").at("outlet_zone_force_mean_N").as_double(), 0.99 * set);
}

// outlet.back_pressure_by: plate (option 1 of
// docs/physics/screw-geometry-and-block-flow.md#back-pressure-options;
// tests/data/cases/tiny_screw_plate.yaml): the granules conveyed past the flight's end fill the chamber, push
// the plate off its seat and leave through the gap, each logged beyond the seat and outside the bore radius;
// the plate stays within its stops; its friction is a partner of the split, which still sums to the
// dissipation; the machine's ledger closes with the plate's work as the outlet work (the zone does nothing).
TEST(FeedRun, PlatePushedOpenLetsTheGranulesOutThroughTheGap) {
  const gt::io::Json s = run_ok("plate", "", kPlate);
  const auto& f = s.at("feed_section");
  EXPECT_EQ(f.at("back_pressure_by").as_string(), "plate");
  const double Rb = 0.0151, Rs = 0.015 - 0.0055;
  EXPECT_NEAR(f.at("outlet_plate_area_m2").as_double(), std::numbers::pi * (Rb * Rb - Rs * Rs), 1e-12);
  EXPECT_NEAR(f.at("outlet_plate_force_set_N").as_double(), 1e3 * f.at("outlet_plate_area_m2").as_double(),
              1e-9);
  EXPECT_GT(f.at("outlet_plate_force_mean_N").as_double(), 0.0);
  EXPECT_GT(f.at("outlet_plate_opening_max_mm").as_double(), 0.0);
  EXPECT_LE(f.at("outlet_plate_opening_max_mm").as_double(), 8.0);
  EXPECT_GE(f.at("outlet_plate_opening_mean_mm").as_double(), 0.0);
  EXPECT_FALSE(f.contains("outlet_zone_force_mean_N"));
  EXPECT_GT(s.at("throughput_kg_per_h").as_double(), 0.0);
  // every granule left through the gap: beyond the seat (z_end 50 mm + chamber 8 mm), outside the bore
  const int rows = outlet_rows("plate");
  EXPECT_GT(rows, 0);
  std::ifstream csv(path_of("plate") / "outlet_granules.csv");
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::stringstream ls(line);
    std::string cell;
    double v[6];
    for (double& x : v) {
      std::getline(ls, cell, ',');
      x = std::stod(cell);
    }
    EXPECT_GT(v[5], 0.058) << line;
    EXPECT_GE(std::hypot(v[3], v[4]), Rb - 1e-6) << line;  // the log has 6 digits
  }
  const auto& partner = s.at("power_by_partner_W");
  EXPECT_TRUE(partner.contains("outlet_plate"));
  const auto& e = s.at("energy_ledger_J");
  EXPECT_NEAR(sum_of(partner) * f.at("window_s").as_double(), e.at("dissipated").as_double(),
              1e-9 * e.at("dissipated").as_double());
  EXPECT_LT(std::abs(e.at("residual").as_double()), 1e-3 * e.at("drive_work").as_double());
}

// A grooved bush in the block-flow baseline (docs/blockflow.md#grooved-bush): 6 grooves 3 mm wide in a
// 30.2 mm bore cover phi = 18/(pi 30.2) of the circumference; with f_b 0.35 and the granules' 0.5,
// f_b' = 0.35 + 0.15 phi = 0.37846 over the 45 mm of 180 mm that are grooved: f_barrel = 0.35712.
TEST(FeedRun, CheckTakesAGroovedBushAsAnEffectiveBarrelFriction) {
  const std::string kase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/feed_30mm_check.yaml";
  const std::string grooves =
      " --set barrel.grooves.kind=axial --set barrel.grooves.count=6 --set 'barrel.grooves.width=3 mm' --set "
      "'barrel.grooves.depth=2 mm' --set 'barrel.grooves.length=135 mm'";
  const gt::test::Result smooth = gt::test::run_granutherm("check " + kase);
  const gt::test::Result grooved = gt::test::run_granutherm("check " + kase + grooves);
  ASSERT_EQ(grooved.code, 0) << grooved.output;
  EXPECT_NE(smooth.output.find("f_barrel 0.35,"), std::string::npos) << smooth.output;
  EXPECT_NE(grooved.output.find("f_barrel 0.357,"), std::string::npos) << grooved.output;
}

// An axial groove on the hopper window's edge would run under the hopper's side wall: with the 90 deg
// opening, 8 grooves (at 45 and 135 deg) are refused naming the key, 6 are not.
TEST(FeedRun, CheckRefusesAGrooveOnTheHopperWindowsEdge) {
  const std::string kase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/feed_30mm_check.yaml";
  auto grooves = [](int n) {
    return " --set barrel.grooves.kind=axial --set barrel.grooves.count=" + std::to_string(n) +
           " --set 'barrel.grooves.width=3 mm' --set 'barrel.grooves.depth=2 mm' --set "
           "'barrel.grooves.length=135 mm'";
  };
  const gt::test::Result eight = gt::test::run_granutherm("check " + kase + grooves(8));
  EXPECT_EQ(eight.code, 2) << eight.output;
  EXPECT_NE(eight.output.find("barrel.grooves.count"), std::string::npos) << eight.output;
  EXPECT_NE(eight.output.find("window's edge at 45 deg"), std::string::npos) << eight.output;
  EXPECT_EQ(gt::test::run_granutherm("check " + kase + grooves(6)).code, 0);
}
