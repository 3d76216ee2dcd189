// SPDX-License-Identifier: MIT
// The granutherm binary: exit code 2 with the key named for every bad case, 0 for good ones,
// --set through the command line, --version.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include "support/run_binary.hpp"

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>

namespace fs = std::filesystem;

namespace {

using gt::test::Result;
Result run(const std::string& args) {
  return gt::test::run_granutherm(args);
}

const std::string kSrc = GT_SOURCE_DIR;

}  // namespace

TEST(Cli, CheckAcceptsTheQuickstart) {
  Result r = run("check " + kSrc + "/cases/quickstart.yaml");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("valid"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("defaults applied"), std::string::npos) << r.output;
}

TEST(Cli, EveryBadCaseExitsTwoAndNamesFileAndLine) {
  int n = 0;
  for (const auto& f : fs::directory_iterator(kSrc + "/tests/data/bad_cases")) {
    Result r = run("check " + f.path().string());
    EXPECT_EQ(r.code, 2) << f.path() << "\n" << r.output;
    EXPECT_NE(r.output.find(f.path().string()), std::string::npos) << r.output;
    ++n;
  }
  EXPECT_GE(n, 20);
}

TEST(Cli, SetOverridesAreValidated) {
  Result ok = run("check " + kSrc + "/cases/quickstart.yaml --set 'materials.PA6.poisson_ratio=0.4'");
  EXPECT_EQ(ok.code, 0) << ok.output;
  Result bad = run("check " + kSrc + "/cases/quickstart.yaml --set 'materials.PA6.poisson_ratio=0.6'");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("materials.PA6.poisson_ratio"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("0 <= x < 0.5"), std::string::npos) << bad.output;
}

TEST(Cli, MissingFileAndUnknownVerbExitTwo) {
  EXPECT_EQ(run("check /nonexistent.yaml").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  EXPECT_EQ(run("").code, 2);
}

TEST(Cli, VersionNamesLibraries) {
  Result r = run("--version");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("SUNDIALS 6."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("HDF5 1."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("Eigen 3."), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("git "), std::string::npos) << r.output;
}

// docs/case-reference.md is generated from the schema; it must not drift.
TEST(Cli, CaseReferenceInDocsMatchesTheSchema) {
  Result r = run("schema --markdown");
  ASSERT_EQ(r.code, 0);
  std::ifstream in(kSrc + "/docs/case-reference.md");
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(), r.output)
      << "docs/case-reference.md is stale: regenerate it with\n  ./build/app/granutherm schema --markdown > "
         "docs/case-reference.md";
}

// A feed-section case: check prints the geometry and the block-flow baseline; run refuses it clearly.
TEST(Cli, FeedCaseCheckPrintsGeometryAndBlockFlow) {
  const std::string feed = kSrc + "/tests/data/cases/feed_30mm_check.yaml";
  Result r = run("check " + feed);
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("Pi_N"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("can build"), std::string::npos) << r.output;
  // docs/design.md#screw-and-barrel: a smooth bore with barrel friction equal to the screw's cannot build
  // pressure.
  Result stall = run("check " + feed + " --set 'interactions[1].sliding_friction=0.2'");
  EXPECT_EQ(stall.code, 0) << stall.output;
  EXPECT_NE(stall.output.find("cannot build"), std::string::npos) << stall.output;
  Result runit = run("run " + feed + " -o /tmp/gt_feed_refused -q");
  EXPECT_EQ(runit.code, 2) << runit.output;
  EXPECT_NE(runit.output.find("has no `feed_run` section"), std::string::npos) << runit.output;
}

// `granutherm bench b1`: the contract's last two lines (docs/design.md#bench-line), on a few steps.
TEST(Cli, BenchB1PrintsTheContractLines) {
  Result r = run("bench b1 --steps 20 --warmup 0 -j 1");
  ASSERT_EQ(r.code, 0) << r.output;
  const std::regex last(R"(b1 check: plate pressure [0-9.e+-]+ Pa, coordination number [0-9.]+\n)"
                        R"(b1: 8000 particles, 20 steps, 1 threads, [0-9.e+-]+ particle-steps/s\n$)");
  EXPECT_TRUE(std::regex_search(r.output, last)) << r.output;
  EXPECT_EQ(run("bench b9").code, 2);
}

// Issue 18: Hertz-Mindlin needs no yield strength; heat does (the plastic contact radius), before "valid".
TEST(Cli, YieldStrengthOnlyWhereAModelUsesIt) {
  const std::string hm = kSrc + "/tests/data/input_bases/tiny_screw_hm_no_yield.yaml";
  Result ok = run("check " + hm);
  EXPECT_EQ(ok.code, 0) << ok.output;
  Result hyst = run("check " + hm + " --set contact.normal_law=hysteretic");
  EXPECT_EQ(hyst.code, 2) << hyst.output;
  EXPECT_NE(hyst.output.find("materials.PA6.yield_strength"), std::string::npos) << hyst.output;
  EXPECT_EQ(hyst.output.find("valid"), std::string::npos) << hyst.output;
  Result heat =
      run("check " + kSrc + "/tests/data/cases/tiny_screw_heat.yaml --set contact.normal_law=hertz_mindlin");
  EXPECT_EQ(heat.code, 0) << heat.output;
}

namespace {
// check of the tiny screw with overrides: exit code and output.
Result check_tiny(const std::string& sets, const std::string& file = "tiny_screw.yaml") {
  return run("check " + kSrc + "/tests/data/cases/" + file + " " + sets);
}
void expect_refused(const Result& r, std::initializer_list<const char*> words) {
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(r.output.find("valid"), std::string::npos) << r.output;
  for (const char* w : words) EXPECT_NE(r.output.find(w), std::string::npos) << w << " not in:\n" << r.output;
}
void expect_warned(const Result& r, const char* words) {
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("warning: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find(words), std::string::npos) << r.output;
}
}  // namespace

// Impossible machines (config/src/feed_fit.cpp), one rule each.
TEST(Cli, GranuleLargerThanTheChannelIsRefused) {
  expect_refused(check_tiny("--set granules.diameter=40mm"),
                 {"granules.diameter 40 mm", "largest granule 42 mm", "screw.channel_depth 5.5 mm",
                  "does not fit the channel"});
  expect_refused(check_tiny("--set screw.channel_depth=2mm"),
                 {"granules.diameter", "screw.channel_depth 2 mm"});
  // a cylinder pellet lies along the channel: long pellets fit where their diameter does
  EXPECT_EQ(check_tiny("--set granules.length_ratio=5", "tiny_screw_pellets.yaml").code, 0);
  expect_refused(check_tiny("--set granules.diameter=5.5mm", "tiny_screw_pellets.yaml"), {"extents"});
}
TEST(Cli, GranuleLargerThanTheHopperWindowIsRefused) {
  expect_refused(check_tiny("--set barrel.hopper_opening_length=4mm --set barrel.length_after_hopper=46mm"),
                 {"cannot enter the hopper window", "barrel.hopper_opening_length 4 mm"});
  expect_refused(check_tiny("--set barrel.hopper_opening_angle=10deg"),
                 {"barrel.hopper_opening_angle 10deg"});
}
TEST(Cli, PlateThatNeverOpensWideEnoughIsRefused) {
  expect_refused(check_tiny("--set outlet.plate.max_opening=4mm", "tiny_screw_plate.yaml"),
                 {"outlet.plate.max_opening", "4.2 mm"});
  EXPECT_EQ(check_tiny("--set outlet.plate.max_opening=4.5mm", "tiny_screw_plate.yaml").code, 0);
}
TEST(Cli, ScrewTheGeometryRefusesIsExitTwoBeforeValid) {
  expect_refused(check_tiny("--set screw.flight_edge_radius=10mm"), {"screw", "tip edge radius"});
}
TEST(Cli, LegalButUselessMachinesAreWarnings) {
  expect_warned(check_tiny("--set granules.diameter=5.3mm"), "deeper than the channel");
  expect_warned(check_tiny("--set barrel.hopper_opening_angle=20deg"), "arch across it");
  expect_warned(check_tiny("--set screw.diameter=14mm --set screw.lead=8mm --set screw.flight_width=2mm "
                           "--set granules.diameter=5mm"),
                "granules per screw turn");
  Result plain = check_tiny("");
  EXPECT_EQ(plain.output.find("warning"), std::string::npos) << plain.output;
}

// A DoE plan or a measured file is validated by `check` as its own verb would, and the verb named.
TEST(Cli, CheckNamesTheVerbOfPlansAndMeasuredFiles) {
  Result plan = run("check " + kSrc + "/cases/doe_small.yaml");
  EXPECT_EQ(plan.code, 0) << plan.output;
  EXPECT_NE(plan.output.find("valid"), std::string::npos) << plan.output;
  EXPECT_NE(plan.output.find("granutherm doe " + kSrc + "/cases/doe_small.yaml"), std::string::npos)
      << plan.output;
  Result measured = run("check " + kSrc + "/cases/measured_example.yaml");
  EXPECT_EQ(measured.code, 0) << measured.output;
  EXPECT_NE(measured.output.find("granutherm balance"), std::string::npos) << measured.output;
  Result bad = run("check " + kSrc + "/tests/data/bad_measured/no_water.yaml");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_EQ(run("check " + kSrc + "/cases/doe_small.yaml --set a=b").code, 2);
}
