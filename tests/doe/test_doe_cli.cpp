// SPDX-License-Identifier: MIT
// `granutherm doe` through the real command line, with real runs of the tiny shear bed (1-2 s each):
// write the design; run two points from the job list under GNU parallel (Debian `parallel`) exactly as a
// user would; --run runs the third and skips those two (resume); a second --run runs nothing; --fit writes
// fit.json and fit_<response>.json; --plot draws the figures. Also: exit codes (2 for a bad plan, 3 for a
// failed point), and docs/doe-plan-reference.md must match the schema.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

#include "doe_test_util.hpp"
#include "granutherm/io/json.hpp"
#include "support/run_binary.hpp"

using gt::doe::test::kSrc;
using gt::doe::test::read_file;
using gt::doe::test::Scratch;
using gt::doe::test::write_file;
using gt::test::Result;
namespace fs = std::filesystem;

namespace {

Result run(const std::string& args) {
  return gt::test::run_granutherm(args);
}

bool have_gnu_parallel() {
  return std::system("parallel --version > /dev/null 2>&1") == 0;
}

bool have_matplotlib() {
  return std::system("/usr/bin/python3 -c 'import matplotlib' > /dev/null 2>&1") == 0;
}

}  // namespace

TEST(DoeCli, RealRunsUnderGnuParallelAndTheLocalRunnerResume) {
  if (!have_gnu_parallel()) GTEST_SKIP() << "GNU parallel is not installed (scripts/setup installs it)";
  Scratch dir("cli_real");
  const std::string plan = kSrc + "/tests/data/doe/shear_speed.yaml";
  const std::string out = dir / "out";
  // 1. Write.
  Result r = run("doe " + plan + " -o " + out);
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("3 points"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("0 finished, 0 failed, 3 pending"), std::string::npos) << r.output;
  // 2. Two points through GNU parallel, from the job list as written.
  const std::string cmd = "head -n 2 " + out + "/jobs_pending.txt | parallel --will-cite -j 2";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << cmd;
  EXPECT_TRUE(fs::exists(out + "/points/001/summary.json"));
  EXPECT_TRUE(fs::exists(out + "/points/002/summary.json"));
  EXPECT_EQ(read_file(out + "/status/001.exit"), "0\n");
  // 3. The local runner resumes: only the third runs.
  r = run("doe " + plan + " -o " + out + " --run -J 2 -j 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ran 1 points (1 finished, 0 failed); skipped 2 finished before"),
            std::string::npos)
      << r.output;
  EXPECT_NE(r.output.find("point 003 finished"), std::string::npos) << r.output;
  EXPECT_EQ(gt::io::read_json_file(out + "/points/003/summary.json").at("threads").as_int(), 1);
  EXPECT_EQ(gt::io::read_json_file(out + "/points/003/summary.json").at("case").as_string(),
            "shear_speed_003");
  r = run("doe " + plan + " -o " + out + " --run");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("ran 0 points"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("3 finished, 0 failed, 0 pending"), std::string::npos) << r.output;
  EXPECT_EQ(read_file(out + "/jobs_pending.txt"), "");
  // 4. Fit: 3 points, linear model (2 terms): 1 residual degree of freedom.
  const bool plot = have_matplotlib();
  r = run("doe " + plan + " -o " + out + " --fit" + (plot ? " --plot" : ""));
  ASSERT_EQ(r.code, 0) << r.output;
  const auto fit = gt::io::read_json_file(out + "/fit.json");
  EXPECT_EQ(fit.at("response").as_string(), "drive_power_W");
  EXPECT_EQ(fit.at("residual_dof").as_int(), 1);
  EXPECT_EQ(fit.at("coefficients").at(1).at("term").as_string(), "V");
  EXPECT_GT(fit.at("coefficients").at(0).at("estimate").as_double(), 0.0);
  EXPECT_TRUE(fs::exists(out + "/fit_shear_bed_coordination_number.json"));
  if (plot) {
    EXPECT_TRUE(fs::exists(out + "/parity.png")) << r.output;
    EXPECT_TRUE(fs::exists(out + "/perturbation.png")) << r.output;
  }
}

TEST(DoeCli, FailedPointExitsThreeAndRetries) {
  Scratch dir("cli_fail");
  const std::string plan = kSrc + "/tests/data/doe/fake_ccd.yaml";
  const std::string out = dir / "out";
  const std::string fake = " --granutherm " + kSrc + "/tests/doe/fake_granutherm.sh";
  Result r = run("doe " + plan + " -o " + out + fake + " --run -J 2 -j 1 --fit");  // (FAKE_FAIL_SEED unset)
  ASSERT_EQ(r.code, 0) << r.output;
  fs::remove_all(out + "/points/010");
  r = gt::test::run_granutherm("doe " + plan + " -o " + out + fake + " --run");
  ASSERT_EQ(r.code, 0) << r.output;  // re-ran 010 as pending
  fs::remove_all(out + "/points/011");
  const std::string failing = "FAKE_FAIL_SEED=3 " + std::string(GT_BINARY_DIR) + "/app/granutherm doe " +
                              plan + " -o " + out + fake + " --run 2>&1";
  ASSERT_EQ(std::system((failing + " > " + dir / "log.txt").c_str()) >> 8, 3);
  const std::string log = read_file(dir / "log.txt");
  EXPECT_NE(log.find("point 011 failed (exit 3)"), std::string::npos) << log;
  EXPECT_NE(log.find("--retry-failed"), std::string::npos) << log;
  r = run("doe " + plan + " -o " + out + fake + " --run");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("1 failed before"), std::string::npos) << r.output;
  r = run("doe " + plan + " -o " + out + fake + " --run --retry-failed --fit");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("11 finished, 0 failed, 0 pending"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("drive_power_W: 11 points"), std::string::npos) << r.output;
}

TEST(DoeCli, BadPlansExitTwo) {
  Scratch dir("cli_bad");
  EXPECT_EQ(run("doe /nonexistent/plan.yaml").code, 2);
  write_file(dir / "p.yaml", "plan:\n  name: p\n  base_case: " + kSrc +
                                 "/tests/data/cases/tiny_shear_bed.yaml\ndesign:\n  kind: full_factorial\n"
                                 "factors:\n  - factor: A\n");
  Result r = run("doe " + dir / "p.yaml" + " -o " + dir / "out");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("needs a base case with `screw`"), std::string::npos) << r.output;
  // The same plan on the screw check case works (--base).
  r = run("doe " + dir / "p.yaml" + " -o " + dir / "out --base " + kSrc +
          "/tests/data/cases/feed_30mm_check.yaml");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir / "out/cases/003.yaml"));
  // Fit without results: exit 2 with the way forward.
  r = run("doe " + dir / "p.yaml" + " -o " + dir / "out --fit --base " + kSrc +
          "/tests/data/cases/feed_30mm_check.yaml");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("no finished points"), std::string::npos) << r.output;
  r = run("doe --help");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.output.find("--retry-failed"), std::string::npos) << r.output;
}

// docs/doe-plan-reference.md is generated from the plan schema; it must not drift.
TEST(DoeCli, PlanReferenceIsCurrent) {
  Result r = run("schema --plan --markdown");
  ASSERT_EQ(r.code, 0);
  EXPECT_EQ(read_file(kSrc + "/docs/doe-plan-reference.md"), r.output)
      << "docs/doe-plan-reference.md is stale: regenerate it with\n"
         "  ./build/app/granutherm schema --plan --markdown > docs/doe-plan-reference.md";
}

// plan.warm_start: with -J 1 the points run in order; the first starts afresh, each later first replicate
// from the nearest finished point (its start time is that point's end), and the second centre replicate
// afresh (its pure error must not be shrunk by a shared start).
TEST(DoeCli, WarmStartsFromTheNearestFinishedPoint) {
  Scratch dir("cli_warm");
  const std::string out = dir / "out";
  Result r = run("doe " + kSrc + "/tests/data/doe/tiny_screw_warm.yaml -o " + out + " --run -J 1 -j 1");
  ASSERT_EQ(r.code, 0) << r.output;
  auto summary = [&](const std::string& id) {
    return gt::io::read_json_file(fs::path(out) / "points" / id / "summary.json");
  };
  auto started_from = [&](const std::string& id) {
    const auto f = summary(id).at("feed_section");
    return f.contains("warm_start_from_s") ? f.at("warm_start_from_s").as_double() : 0.0;
  };
  const double end1 = summary("001").at("simulated_time_s").as_double();
  EXPECT_EQ(started_from("001"), 0.0);
  EXPECT_NEAR(started_from("002"), end1, 1e-9);  // 003 (nearer) had not run yet
  EXPECT_NEAR(started_from("003"), end1, 1e-9);  // 001 and 002 equally near: the first id
  EXPECT_EQ(started_from("004"), 0.0);           // the second centre replicate
  EXPECT_EQ(read_file(out + "/warm/004.txt"), "");
  EXPECT_NE(read_file(out + "/jobs.txt").find("--start-from"), std::string::npos);
}
