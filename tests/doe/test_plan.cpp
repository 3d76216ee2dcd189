// SPDX-License-Identifier: MIT
// Plans and the factor -> case mapping. The seven seed factors on the 30 mm feed-section check case
// (granules made cylinders): every written case resolves, round-trips, and holds the expected values
// (screw speed from Pi_N with the point's D, h = (h/D) D, the geometrically similar screw, the friction of
// both wall pairs, ...). Generic factors, replicate seeds, plan.set, idempotent writing, and located errors
// for plans that do not fit their base case. The shipped plans (cases/doe_small.yaml, cases/doe_seed.yaml)
// resolve against the screw check case.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "doe_test_util.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/doe/plan.hpp"
#include "granutherm/doe/study.hpp"
#include "granutherm/io/json.hpp"

using namespace gt::doe;
using gt::doe::test::kSrc;
using gt::doe::test::read_file;
using gt::doe::test::replaced;
using gt::doe::test::Scratch;
using gt::doe::test::write_file;

namespace {

const std::string kFeed = kSrc + "/tests/data/cases/feed_30mm_check.yaml";
const std::string kShear = kSrc + "/tests/data/cases/tiny_shear_bed.yaml";

// The 30 mm check case with cylinder granules (factor D needs them).
std::string cylinder_base(const Scratch& dir) {
  const std::string path = dir / "feed_cylinders.yaml";
  write_file(path, replaced(read_file(kFeed), "shape: sphere", "shape: cylinder\n  length_ratio: 1.5"));
  return path;
}

std::string plan_text(const std::string& base, const std::string& design, const std::string& factors,
                      const std::string& name = "p") {
  return "plan:\n  name: " + name + "\n  base_case: " + base + "\ndesign:\n" + design + "factors:\n" +
         factors;
}

Plan plan_from(const Scratch& dir, const std::string& text, const std::string& file = "plan.yaml") {
  write_file(dir / file, text);
  return load_plan(dir / file);
}

// The message of the ConfigError that `f` throws ("" if none).
template <class F>
std::string config_error(F f) {
  try {
    f();
  } catch (const gt::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(DoePlan, SeedFactorsDefaultToTheSeedRanges) {
  Scratch dir("seed_defaults");
  const Plan p = plan_from(dir, plan_text(kFeed, "  kind: box_behnken\n",
                                          "  - factor: A\n  - factor: channel_depth_ratio\n  - factor: C\n"
                                          "  - factor: D\n  - factor: E\n  - factor: F\n  - factor: G\n"));
  ASSERT_EQ(p.factors.size(), 7u);
  EXPECT_EQ(p.symbols(), (std::vector<std::string>{"A", "B", "C", "D", "E", "F", "G"}));
  EXPECT_EQ(p.factors[0].low, 1.04e-4);
  EXPECT_EQ(p.factors[0].high, 4.43e-4);
  EXPECT_EQ(p.factors[1].low, 0.15);
  EXPECT_EQ(p.factors[1].high, 0.2);
  EXPECT_EQ(p.factors[2].unit, "mm");
  EXPECT_EQ(p.factors[2].low, 2.0);
  EXPECT_EQ(p.factors[3].high, 2.0);
  EXPECT_EQ(p.factors[4].low, 36.0);
  EXPECT_EQ(p.factors[4].high, 164.0);
  EXPECT_EQ(p.factors[4].unit, "bar");
  EXPECT_EQ(p.factors[5].low, 0.1);
  EXPECT_EQ(p.factors[5].high, 0.4);
  EXPECT_EQ(p.factors[5].walls, (std::vector<std::string>{"screw", "barrel"}));
  EXPECT_EQ(p.factors[6].low, 30.0);
  EXPECT_EQ(p.factors[6].high, 60.0);
  EXPECT_EQ(p.fit.primary, "specific_drive_power_J_per_g");
  EXPECT_EQ(p.all_responses(), (std::vector<std::string>{"specific_drive_power_J_per_g", "drive_power_W"}));
  EXPECT_EQ(p.fit.model, Model::quadratic);
  EXPECT_EQ(build_design(p).points.size(), 57u);  // Box-Behnken 7: 56 + 1 centre
}

TEST(DoePlan, SevenScrewFactorsGiveTheExpectedCases) {
  Scratch dir("seven");
  const std::string base = cylinder_base(dir);
  const Plan plan = plan_from(dir, plan_text(base, "  kind: box_behnken\n  center_points: 1\n",
                                             "  - factor: A\n  - factor: B\n  - factor: C\n  - factor: D\n"
                                             "  - factor: E\n  - factor: F\n  - factor: G\n",
                                             "seven"));
  const Study s = prepare_study(plan, dir.path() / "out");
  write_study(s, "granutherm");
  ASSERT_EQ(s.points.size(), 57u);
  const double root = std::sqrt(1150.0 / 600e6);  // sqrt(rho/G) of PA6 [s/m]
  int corner = 0;
  for (const auto& p : s.points) {
    const auto c = gt::config::load_case((dir.path() / "out" / "cases" / (p.id + ".yaml")).string(),
                                         gt::config::case_schema());
    EXPECT_EQ(c.yaml(), p.case_yaml) << "the written case reads back to itself";
    const double PiN = p.physical[0], hD = p.physical[1], Dp = p.physical[2] * 1e-3, LD = p.physical[3],
                 pb = p.physical[4] * 1e5, mu = p.physical[5], D = p.physical[6] * 1e-3;
    const double tol = 1e-9;
    EXPECT_EQ(c.text("case.name"), "seven_" + p.id);
    EXPECT_NEAR(c.si("screw.diameter"), D, tol * D);
    EXPECT_NEAR(c.si("screw.speed"), 2.0 * std::numbers::pi * PiN / (D * root), 1e-9);  // rad/s
    EXPECT_NEAR(c.si("screw.channel_depth"), hD * D, tol * D);
    EXPECT_NEAR(c.si("screw.lead"), D, tol * D);                // square pitch kept
    EXPECT_NEAR(c.si("screw.flight_width"), 0.1 * D, tol * D);  // e/D = 3/30 kept
    EXPECT_NEAR(c.si("barrel.hopper_opening_length"), 3.0 * D, tol * D);
    EXPECT_NEAR(c.si("barrel.length_after_hopper"), 6.0 * D, tol * D);
    EXPECT_NEAR(c.si("screw.flight_clearance"), 0.1e-3, 1e-15);    // not scaled
    EXPECT_NEAR(c.si("screw.flight_edge_radius"), 0.3e-3, 1e-15);  // not scaled
    EXPECT_NEAR(c.si("granules.diameter"), Dp, tol * Dp);
    EXPECT_NEAR(c.si("granules.length_ratio"), LD, 1e-12);
    EXPECT_NEAR(c.si("outlet.back_pressure"), pb, tol * pb);
    EXPECT_EQ(c.si("interactions[0].sliding_friction"), 0.5);          // PA6-PA6: internal, untouched
    EXPECT_NEAR(c.si("interactions[1].sliding_friction"), mu, 1e-12);  // PA6-barrel_steel
    EXPECT_NEAR(c.si("interactions[2].sliding_friction"), mu, 1e-12);  // PA6-screw_steel
    EXPECT_TRUE(p.block_flow.is_object()) << "screw case with block_flow: the baseline is evaluated";
    // The seed's speed table: Pi_N = 4.43e-4 is 640 rpm at 30 mm, 1.04e-4 is 75 rpm at 60 mm.
    if (p.coded[0] == 1 && p.coded[6] == -1) {
      EXPECT_NEAR(c.si("screw.speed") * 60.0 / (2.0 * std::numbers::pi), 640.0, 0.5);
      ++corner;
    }
    if (p.coded[0] == -1 && p.coded[6] == 1) {
      EXPECT_NEAR(c.si("screw.speed") * 60.0 / (2.0 * std::numbers::pi), 75.0, 0.2);
      ++corner;
    }
  }
  EXPECT_EQ(corner, 4);  // A and G share one block (BIBD): 2 runs at each of the two corners
  // design.json records the points; the job list has one line per point.
  const auto j = gt::io::read_json_file(dir.path() / "out" / "design.json");
  EXPECT_EQ(j.at("points").size(), 57u);
  EXPECT_EQ(j.at("factors").at(6).at("symbol").as_string(), "G");
  const std::string jobs = read_file(dir / "out/jobs.txt");
  EXPECT_EQ(std::count(jobs.begin(), jobs.end(), '\n'), 57);
  EXPECT_NE(jobs.find("granutherm run cases/001.yaml -o points/001"), std::string::npos) << jobs;
}

TEST(DoePlan, GeometryWithoutSpeedFactorKeepsRpm) {
  // G alone: the screw is scaled, the speed in rpm stays (Pi_N then changes with D).
  Scratch dir("g_alone");
  const Plan plan = plan_from(dir, plan_text(kFeed, "  kind: full_factorial\n  center_points: 0\n",
                                             "  - factor: G\n  - factor: B\n    low: 0.15\n    high: 0.2\n"));
  const Study s = prepare_study(plan, dir.path() / "out");
  ASSERT_EQ(s.points.size(), 4u);
  for (const auto& p : s.points) {
    const auto c = gt::config::load_case_text(p.case_yaml, "case", gt::config::case_schema());
    EXPECT_NEAR(c.si("screw.speed"), 300.0 * 2.0 * std::numbers::pi / 60.0, 1e-9);
    EXPECT_NEAR(c.si("screw.channel_depth"), p.physical[1] * p.physical[0] * 1e-3, 1e-12);
  }
}

TEST(DoePlan, GenericFactorsAndReplicateSeeds) {
  const Plan plan = load_plan(kSrc + "/tests/data/doe/fake_ccd.yaml");
  EXPECT_EQ(plan.symbols(), (std::vector<std::string>{"A", "B"}));
  EXPECT_EQ(plan.base_case.lexically_normal(), std::filesystem::path(kShear).lexically_normal());
  Scratch dir("generic");
  const Study s = prepare_study(plan, dir.path() / "out");
  ASSERT_EQ(s.points.size(), 11u);  // 4 cube + 4 axial + 3 centre
  for (size_t r = 0; r < s.points.size(); ++r) {
    const auto& p = s.points[r];
    const auto c = gt::config::load_case_text(p.case_yaml, "case", gt::config::case_schema());
    EXPECT_NEAR(c.si("shear_bed.sliding_speed"), 0.5 + 0.2 * p.coded[0], 1e-12);
    EXPECT_NEAR(c.si("shear_bed.normal_pressure"), 0.5e6 + 0.1e6 * p.coded[1], 1e-6);
    EXPECT_EQ(p.replicate, r < 8 ? 0 : static_cast<int>(r) - 8);
    EXPECT_EQ(c.integer("numerics.seed"), r < 8 ? 1 : static_cast<long long>(r) - 7) << p.id;
    EXPECT_TRUE(p.block_flow.is_null()) << "no screw: no block-flow baseline";
  }
}

TEST(DoePlan, PlanSetOverridesTheBase) {
  Scratch dir("set");
  const Plan plan = plan_from(
      dir, "plan:\n  name: s\n  base_case: " + kShear +
               "\n  set: [\"output.frame_interval=3 ms\", \"granules.shape=cylinder\", "
               "\"granules.length_ratio=1.2\"]\n"
               "design:\n  kind: full_factorial\n  center_points: 0\n"
               "factors:\n  - name: L/D\n    key: granules.length_ratio\n    low: 1\n    high: 2\n");
  const Study s = prepare_study(plan, dir.path() / "out");
  ASSERT_EQ(s.points.size(), 2u);
  const auto c = gt::config::load_case_text(s.points[1].case_yaml, "case", gt::config::case_schema());
  EXPECT_EQ(c.text("granules.shape"), "cylinder");
  EXPECT_EQ(c.si("granules.length_ratio"), 2.0);  // the factor after plan.set
  EXPECT_NEAR(c.si("output.frame_interval"), 3e-3, 1e-15);
}

TEST(DoePlan, WritingIsIdempotentAndRefusesAnotherDesign) {
  Scratch dir("idempotent");
  const std::string base = kSrc + "/tests/data/doe/fake_ccd.yaml";
  const Plan plan = load_plan(base);
  const Study s = prepare_study(plan, dir.path() / "out");
  write_study(s, "granutherm");
  const std::string first = read_file(dir / "out/cases/005.yaml");
  write_study(s, "granutherm");
  EXPECT_EQ(read_file(dir / "out/cases/005.yaml"), first);
  // The same plan with another range is another design.
  const std::string other = replaced(read_file(base), "high: 0.7", "high: 0.8");
  write_file(dir / "fake_ccd.yaml", replaced(other, "../cases/tiny_shear_bed.yaml", kShear));
  const Study t = prepare_study(load_plan(dir / "fake_ccd.yaml"), dir.path() / "out");
  const std::string msg = config_error([&] { write_study(t, "granutherm"); });
  EXPECT_NE(msg.find("already holds another design"), std::string::npos) << msg;
}

TEST(DoePlan, LocatedErrors) {
  Scratch dir("errors");
  struct Bad {
    std::string base, design, factors, expect;
  };
  const std::string ff = "  kind: full_factorial\n";
  const std::vector<Bad> bad = {
      {kFeed, ff, "  - factor: D\n", "needs cylinder granules"},
      {kShear, ff, "  - factor: A\n", "needs a base case with `screw`"},
      {kShear, ff, "  - name: x\n    key: shear_bed.speed\n    low: 1\n    high: 2\n    unit: m/s\n",
       "not a key of the case schema"},
      {kShear, ff, "  - name: x\n    key: shear_bed.sliding_speed\n    low: 1\n    high: 2\n", "give `unit`"},
      {kShear, ff, "  - name: x\n    key: shear_bed.sliding_speed\n    low: 1\n    high: 2\n    unit: bar\n",
       "unit 'bar' has dimension"},
      {kShear, ff, "  - name: x\n    key: shear_bed.granule_count\n    low: 1\n    high: 2\n",
       "not a whole number"},
      {kShear, ff, "  - name: x\n    key: interactions[1].sliding_friction\n    low: 0.3\n    high: 0.3\n",
       "high must be greater than low"},
      {kShear, ff, "  - name: x\n    key: shear_bed.sliding_speed\n", "missing `low`"},
      {kFeed, ff, "  - factor: E\n  - factor: back_pressure\n", "given twice"},
      {kFeed, ff,
       "  - factor: A\n  - name: n\n    key: screw.speed\n    low: 100\n    high: 200\n    unit: rpm\n",
       "already set by seed factor A"},
      {kFeed, "  kind: box_behnken\n", "  - factor: A\n  - factor: E\n",
       "Box-Behnken designs exist here for 3 to 7"},
      {kFeed, "  kind: latin_hypercube\n", "  - factor: A\n", "latin_hypercube needs `points`"},
      {kFeed, "  kind: fractional_factorial\n", "  - factor: A\n  - factor: E\n  - factor: F\n",
       "needs `fraction`"},
      {kFeed, "  kind: fractional_factorial\n  generators: [\"F = AZ\"]\n",
       "  - factor: A\n  - factor: E\n  - factor: F\n", "'Z' is not the symbol"},
      {kFeed, ff, "  - factor: F\n    walls: [hopper]\n", "walls are `screw` and `barrel`"},
      // A point whose case is invalid: 0.15 mm granules wedge into the 0.1 mm clearance.
      {kFeed, ff, "  - factor: C\n    low: 0.15\n    high: 4\n", "design point 001 (C = -1)"},
  };
  for (const auto& b : bad) {
    write_file(dir / "bad.yaml", plan_text(b.base, b.design, b.factors));
    const std::string msg = config_error([&] {
      const Plan p = load_plan(dir / "bad.yaml");
      (void)prepare_study(p, dir.path() / "out");
    });
    EXPECT_NE(msg.find(b.expect), std::string::npos) << "expected '" << b.expect << "' in: " << msg;
    EXPECT_NE(msg.find("bad.yaml"), std::string::npos) << msg;
  }
  // Schema errors carry the line.
  write_file(dir / "bad.yaml", plan_text(kFeed, "  kind: central_composit\n", "  - factor: A\n"));
  const std::string msg = config_error([&] { (void)load_plan(dir / "bad.yaml"); });
  EXPECT_NE(msg.find("bad.yaml:5"), std::string::npos) << msg;
  EXPECT_NE(msg.find("design.kind"), std::string::npos) << msg;
}

TEST(DoePlan, FindCaseKey) {
  ASSERT_NE(find_case_key("materials.PA6.density"), nullptr);
  EXPECT_EQ(find_case_key("materials.PA6.density")->kind, gt::config::Kind::kQuantity);
  ASSERT_NE(find_case_key("interactions[1].sliding_friction"), nullptr);
  EXPECT_EQ(find_case_key("interactions[1].sliding_friction")->kind, gt::config::Kind::kNumber);
  EXPECT_NE(find_case_key("numerics.dem.time_step_fraction"), nullptr);
  EXPECT_EQ(find_case_key("shear_bed"), nullptr);
  EXPECT_EQ(find_case_key("materials.density"), nullptr);
  EXPECT_EQ(find_case_key("interactions.sliding_friction"), nullptr);
  EXPECT_EQ(find_case_key("screw.speed.x"), nullptr);
}

TEST(DoePlan, ShippedPlansResolveOnTheScrewCheckCase) {
  // cases/doe_small.yaml: screw speed, back pressure, friction; at least 4 residual degrees of freedom for
  // the quadratic model. Resolved on its own base, cases/quickstart.yaml: its `set` pins the zone quickstart
  // it was measured on (feed_run keys), which the 30 mm check case, without a hopper, cannot take.
  Scratch dir("shipped");
  const Plan small = load_plan(kSrc + "/cases/doe_small.yaml");
  const Study s = prepare_study(small, dir.path() / "small");
  std::vector<std::string> names;
  for (const auto& f : small.factors) names.push_back(f.name);
  EXPECT_EQ(names, (std::vector<std::string>{"screw_speed", "back_pressure", "external_friction"}));
  const size_t terms = model_terms(3, small.fit.model).size();
  EXPECT_GE(static_cast<int>(s.points.size()) - static_cast<int>(terms), 4);
  EXPECT_EQ(load_plan(kSrc + "/cases/doe_small.yaml").base_case.lexically_normal(),
            std::filesystem::path(kSrc + "/cases/quickstart.yaml").lexically_normal());
  // cases/doe_seed.yaml: all seven factors over the seed ranges.
  const Plan seed = load_plan(kSrc + "/cases/doe_seed.yaml", kFeed);
  EXPECT_EQ(seed.factors.size(), 7u);
  const Study t = prepare_study(seed, dir.path() / "seed");
  EXPECT_GE(static_cast<int>(t.points.size()) - static_cast<int>(model_terms(7, seed.fit.model).size()), 4);
  // ... and on its own base, the quickstart with heat: every point is a valid case, the 60 mm ones with the
  // barrel's thermal model and its thermocouples scaled with the screw (before, the 30 mm stand's cooling
  // bores at 66 mm lay inside the 60.2 mm bore and the plan could not be written)
  const Plan own = load_plan(kSrc + "/cases/doe_seed.yaml");
  const Study u = prepare_study(own, dir.path() / "seed_own");
  write_study(u, "granutherm");
  const auto q = gt::config::load_case(kSrc + "/cases/quickstart.yaml", gt::config::case_schema());
  int big = 0;
  for (const auto& p : u.points) {
    const auto c = gt::config::load_case((dir.path() / "seed_own" / "cases" / (p.id + ".yaml")).string(),
                                         gt::config::case_schema());
    const double scale = c.si("screw.diameter") / q.si("screw.diameter");
    EXPECT_NEAR(c.si("heat.barrel.outer_diameter"), scale * q.si("heat.barrel.outer_diameter"), 1e-12);
    EXPECT_NEAR(c.si("heat.barrel.cooling.pitch_diameter"),
                scale * q.si("heat.barrel.cooling.pitch_diameter"), 1e-12);
    EXPECT_NEAR(c.si("heat.thermocouples[1].z"), scale * q.si("heat.thermocouples[1].z"), 1e-12);
    EXPECT_NEAR(c.si("heat.thermocouples[1].depth"), scale * q.si("heat.thermocouples[1].depth"), 1e-12);
    big += scale > 1.5;
  }
  EXPECT_GT(big, 0);
}
