// SPDX-License-Identifier: MIT
// `granutherm thermocouples RUN...` through the binary on two runs of tests/data/cases/tiny_screw_heat.yaml
// (0.01 and 0.03 bar): from the barrel field file it reproduces each run's own 3-pair estimate (so it reads
// the field as the thermocouple model does), and the placement it proposes keeps the estimate's error
// within 5 % at both points, below the case's own placement's (+15 to +19 %), with every sensor after the
// hopper opening and outside the cooling bores' ring.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <regex>
#include <string>

#include "granutherm/io/json.hpp"
#include "support/run_binary.hpp"

namespace fs = std::filesystem;

TEST(ThermocouplePlacement, ReproducesTheRunsEstimateAndProposesABetterPlacement) {
  const std::string kase = std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw_heat.yaml";
  const fs::path tmp = fs::temp_directory_path();
  const fs::path a = tmp / ("gt_test_tc_a_" + std::to_string(getpid())),
                 b = tmp / ("gt_test_tc_b_" + std::to_string(getpid()));
  ASSERT_EQ(gt::test::run_granutherm("run " + kase + " -o " + a.string() + " -j 1 -q").code, 0);
  ASSERT_EQ(gt::test::run_granutherm("run " + kase + " -o " + b.string() +
                                     " -j 1 -q --set 'outlet.back_pressure=0.03 bar'")
                .code,
            0);
  const gt::test::Result r =
      gt::test::run_granutherm("thermocouples " + a.string() + " " + b.string() + " --top 1");
  ASSERT_EQ(r.code, 0) << r.output;
  // each run: model, case's pairs from the field file, error, (the run's own estimate)
  const std::regex row(R"(gt_test_tc_[ab]_\d+\s+(\S+)\s+(\S+)\s+(\S+) %\s+\((\S+) W\))");
  double worst_case = 0.0;
  int rows = 0;
  for (auto it = std::sregex_iterator(r.output.begin(), r.output.end(), row); it != std::sregex_iterator();
       ++it) {
    const double from_file = std::stod((*it)[2]), own = std::stod((*it)[4]);
    EXPECT_NEAR(from_file, own, 1e-3 * std::abs(own)) << r.output;
    worst_case = std::max(worst_case, std::abs(std::stod((*it)[3])));
    ++rows;
  }
  ASSERT_EQ(rows, 2) << r.output;
  std::smatch m;
  ASSERT_TRUE(std::regex_search(
      r.output, m, std::regex(R"(z (\S+), (\S+), (\S+) mm; depths (\S+) and (\S+) mm: (\S+) %)")))
      << r.output;
  const double best = std::stod(m[6]);
  EXPECT_LE(best, 5.0) << r.output;
  EXPECT_LT(best, worst_case) << r.output;
  for (int k = 1; k <= 3; ++k) EXPECT_GT(std::stod(m[k]), 20.0) << "after the 20 mm opening: " << r.output;
  for (int k = 4; k <= 5; ++k) {  // the ring: pitch radius 25 mm +- 3 mm, bore radius 15.1 mm
    const double rad = 15.1 + std::stod(m[k]);
    EXPECT_TRUE(rad < 22.0 - 0.99 || rad > 28.0 + 0.99) << rad << " " << r.output;
  }
  fs::remove_all(a), fs::remove_all(b);
}
