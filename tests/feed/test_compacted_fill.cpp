// SPDX-License-Identifier: MIT
// `feed_run.initial_fill: compacted` through the binary (tests/data/cases/tiny_screw.yaml with 3 mm and
// 2 mm granules in its 5.5 mm channel: two layers): the staggered lattice holds more granules than the loose
// random fill (measured: 1.79x and 1.47x), none overlaps another or a wall beyond the pinch level, and the
// run steps with its ledger closed. With 2 mm granules, thinner than the 3 mm flight, both fills once could
// place a granule wholly inside the flight, where the geometry's query does not see it (the run then
// stopped at its first step on a 220 % overlap): ScrewBarrelGeometry::inside_flight now refuses it.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "granutherm/io/json.hpp"
#include "support/run_binary.hpp"

namespace fs = std::filesystem;

namespace {

gt::io::Json fill_run(const std::string& fill, const std::string& extra) {
  const fs::path out = fs::temp_directory_path() / ("gt_test_fill_" + fill + "_" + std::to_string(getpid()));
  fs::remove_all(out);
  const gt::test::Result r = gt::test::run_granutherm(
      "run " + std::string(GT_SOURCE_DIR) + "/tests/data/cases/tiny_screw.yaml -o " + out.string() +
      " -j 1 -q --set 'feed_run.duration=3 ms' --set 'feed_run.measure_after=1 ms' --set "
      "'feed_run.initial_fill=" +
      fill + "' " + extra);
  EXPECT_EQ(r.code, 0) << r.output;
  gt::io::Json s = gt::io::read_json_file(out / "summary.json");
  fs::remove_all(out);
  return s;
}

}  // namespace

TEST(CompactedFill, HoldsMoreGranulesThanTheLooseFillWithoutOverlaps) {
  for (const std::string size : {"--set 'granules.diameter=3 mm'", "--set 'granules.diameter=2 mm'"}) {
    const gt::io::Json loose = fill_run("channel", size), lattice = fill_run("compacted", size);
    const long long n_loose = loose.at("granules").at("initial_fill").as_int();
    const long long n_lattice = lattice.at("granules").at("initial_fill").as_int();
    EXPECT_GT(n_lattice, 1.3 * static_cast<double>(n_loose))
        << size << ": " << n_lattice << " vs " << n_loose;
    EXPECT_EQ(lattice.at("feed_section").at("pinches").at("contact_steps").as_int(), 0) << size;
    EXPECT_LT(std::abs(lattice.at("energy_ledger_J").at("residual_rel").as_double()), 1e-4) << size;
  }
}
