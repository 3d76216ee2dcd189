// SPDX-License-Identifier: MIT
// The shipped shear bed and pellet bed give bit-identical answers to the stored references
// (tests/data/regression/): summary values, run.h5 datasets and frames. The quickstart's reference is
// checked by tests/coupling/test_quickstart.cpp on the run that test makes anyway (no second 3-minute run).
// The references were made before the layout move of the architecture issue and remade once, when the
// ledger's sums became per work block (their headers say what changed); any later change that alters a bit of
// them is a change of the answers and must say so.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <string>

#include "regression/regression.hpp"

namespace fs = std::filesystem;

namespace {

void expect_identical(const std::string& case_name) {
  const fs::path out =
      fs::temp_directory_path() / ("gt_test_regression_" + case_name + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  // Two threads: the answers are the same at any thread count (tests/dem), and the references were made so.
  const gt::test::Result r = gt::test::run_granutherm("run " + std::string(GT_SOURCE_DIR) + "/cases/" +
                                                      case_name + ".yaml -o " + out.string() + " -j 2 -q");
  ASSERT_EQ(r.code, 0) << r.output;
  const gt::test::Result cmp = gt::test::compare_with_reference(out, case_name);
  EXPECT_EQ(cmp.code, 0) << cmp.output;
  fs::remove_all(out);
}

}  // namespace

TEST(Regression, ShearBedIsBitIdenticalToItsReference) {
  expect_identical("shear_bed");
}

TEST(Regression, PelletBedIsBitIdenticalToItsReference) {
  expect_identical("pellet_bed");
}
