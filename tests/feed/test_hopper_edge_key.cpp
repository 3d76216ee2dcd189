// SPDX-License-Identifier: MIT
// barrel.hopper_edge_radius through the binary: accepted from 0 to half the opening's length, refused with
// exit 2 naming the key for a negative value, another dimension, NaN, more than half the opening, an
// opening angle of 180 deg, a grooved bore (docs/screw-geometry.md#rounded-hopper-edge).
#include <gtest/gtest.h>

#include "support/run_binary.hpp"

#include <string>

namespace {

const std::string kCase = std::string(GT_SOURCE_DIR) + "/cases/quickstart.yaml";  // 60 mm opening, 90 deg

gt::test::Result check(const std::string& sets) {
  return gt::test::run_granutherm("check " + kCase + " " + sets);
}

void expect_refused(const std::string& sets, const std::string& says = "") {
  const gt::test::Result r = check(sets);
  EXPECT_EQ(r.code, 2) << sets << "\n" << r.output;
  EXPECT_NE(r.output.find("barrel.hopper_edge_radius"), std::string::npos) << sets << "\n" << r.output;
  if (!says.empty()) {
    EXPECT_NE(r.output.find(says), std::string::npos) << sets << "\n" << r.output;
  }
}

}  // namespace

TEST(HopperEdgeKey, AcceptedWithinItsRange) {
  for (const char* v : {"0 mm", "1 mm", "30 mm"}) {
    const gt::test::Result r = check(std::string("--set 'barrel.hopper_edge_radius=") + v + "'");
    EXPECT_EQ(r.code, 0) << v << "\n" << r.output;
  }
}

TEST(HopperEdgeKey, RefusedWithTheKeyNamed) {
  expect_refused("--set 'barrel.hopper_edge_radius=-1 mm'");
  expect_refused("--set 'barrel.hopper_edge_radius=1 kg'");
  expect_refused("--set 'barrel.hopper_edge_radius=nan mm'");
  expect_refused("--set 'barrel.hopper_edge_radius=30.001 mm'", "half the opening");
  {  // 180 deg: refused by the edge radius' rule; on a branch where the angle's own bound still refuses
     // 180 deg (issue 18, point 4) that key is named instead
    const gt::test::Result r =
        check("--set 'barrel.hopper_edge_radius=1 mm' --set 'barrel.hopper_opening_angle=180 deg'");
    EXPECT_EQ(r.code, 2) << r.output;
    EXPECT_TRUE(r.output.find("barrel.hopper_edge_radius") != std::string::npos ||
                r.output.find("barrel.hopper_opening_angle: value '180 deg': out of range") !=
                    std::string::npos)
        << r.output;
  }
  expect_refused(
      "--set 'barrel.hopper_edge_radius=1 mm' --set 'barrel.grooves.kind=axial' --set "
      "'barrel.grooves.count=4' --set 'barrel.grooves.width=4 mm' --set 'barrel.grooves.depth=1 mm' "
      "--set 'barrel.grooves.length=60 mm'",
      "grooved");
}
