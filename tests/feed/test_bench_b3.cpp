// SPDX-License-Identifier: MIT
// `granutherm bench b3 --start RUN` through the binary (docs/benchmarks.md, bench/b3/README.md): a feed run
// continued from its end checkpoint for a fixed number of steps, with the case read from the run's own
// run.h5 (its --set overrides included), on the tiny feed section (tests/data/cases/tiny_screw.yaml,
// shortened). The contract line; a folder or a checkpoint file as the start; the run's own law or a refusal
// (exit 2) for another one; a missing start (exit 2); the start run's folder left as it was.
#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <regex>
#include <string>

#include "support/run_binary.hpp"

namespace fs = std::filesystem;

namespace {

const std::string kCase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw.yaml";

// One fill for all tests: 30 ms, the window open from 10 ms (the start state is inside it, as B3's is).
class BenchB3 : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("gt_test_bench_b3_" + std::to_string(getpid()));
    fs::remove_all(dir_);
    const gt::test::Result r = gt::test::run_granutherm(
        "run " + kCase + " -o " + dir_.string() +
        " -j 1 -q --set 'feed_run.duration=30 ms' --set 'feed_run.measure_after=10 ms'");
    ASSERT_EQ(r.code, 0) << r.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static fs::path dir_;
};
fs::path BenchB3::dir_;

std::string last_line(const std::string& s) {
  const size_t end = s.find_last_not_of('\n');
  const size_t begin = s.rfind('\n', end);
  return s.substr(begin == std::string::npos ? 0 : begin + 1,
                  end - (begin == std::string::npos ? 0 : begin + 1) + 1);
}

}  // namespace

TEST_F(BenchB3, ContinuesTheRunAndPrintsTheContractLine) {
  const auto before = fs::last_write_time(dir_ / "checkpoint.bin");
  const gt::test::Result r =
      gt::test::run_granutherm("bench b3 --start " + dir_.string() + " --steps 30 --warmup 5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(
      std::regex_match(last_line(r.output),
                       std::regex(R"(b3: \d+ particles, 30 steps, 1 threads, [0-9.e+]+ particle-steps/s)")))
      << r.output;
  // the start is the run's end: its time and the case's law
  EXPECT_NE(r.output.find("(t = 0.03"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("hysteretic contacts"), std::string::npos) << r.output;
  EXPECT_EQ(fs::last_write_time(dir_ / "checkpoint.bin"), before);  // nothing written into the start's folder
}

TEST_F(BenchB3, TakesTheCheckpointFileAndTheRunsOwnLaw) {
  const gt::test::Result r =
      gt::test::run_granutherm("bench b3 --start " + (dir_ / "checkpoint.bin").string() +
                               " --steps 10 --warmup 0 --law hysteretic -j 2");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(last_line(r.output).find("10 steps, 2 threads"), std::string::npos) << r.output;
}

TEST_F(BenchB3, RefusesAnotherLawAndAMissingStart) {
  const gt::test::Result law =
      gt::test::run_granutherm("bench b3 --start " + dir_.string() + " --law hertz_mindlin");
  EXPECT_EQ(law.code, 2) << law.output;
  EXPECT_NE(law.output.find("the start state's own law, hysteretic"), std::string::npos) << law.output;
  const gt::test::Result none = gt::test::run_granutherm("bench b3 --steps 10");
  EXPECT_EQ(none.code, 2) << none.output;
  EXPECT_NE(none.output.find("--start"), std::string::npos) << none.output;
  const gt::test::Result empty = gt::test::run_granutherm("bench b3 --start " + (dir_ / "nothing").string());
  EXPECT_EQ(empty.code, 2) << empty.output;
  EXPECT_NE(empty.output.find("is missing"), std::string::npos) << empty.output;
  const gt::test::Result b2 = gt::test::run_granutherm("bench b2 --start " + dir_.string());
  EXPECT_EQ(b2.code, 2) << b2.output;
}
