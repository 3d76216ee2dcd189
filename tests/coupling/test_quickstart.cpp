// SPDX-License-Identifier: MIT
// The default case answers every row of docs/design.md#answers (issue 7):
// `granutherm run cases/quickstart.yaml` gives throughput, drive power and its splits, the estimator,
// thermocouples and the heat flow they imply, granule temperatures along the channel and at the outlet, the
// water bath, and an enthalpy balance whose residual is below 2 % of the drive power; its numbers lie inside
// the bounds of docs/physics/sanity-bounds.md; and it tells the truth about steady state (issue 19): it runs
// until stationary and gets there within its limit. About 3.5 minutes on one core: the longest test of the
// suite.
#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <string>

#include "granutherm/io/json.hpp"
#include "regression/regression.hpp"
#include "support/run_binary.hpp"

namespace fs = std::filesystem;

TEST(Quickstart, AnswersEveryRowAndTheEnthalpyBalanceCloses) {
  const fs::path out = fs::temp_directory_path() / ("gt_test_quickstart_" + std::to_string(getpid()));
  fs::remove_all(out);
  const gt::test::Result r = gt::test::run_granutherm(
      "run " + std::string(GT_SOURCE_DIR) + "/cases/quickstart.yaml -o " + out.string() + " -j 1 -q");
  ASSERT_EQ(r.code, 0) << r.output;
  const gt::io::Json s = gt::io::read_json_file(out / "summary.json");
  for (const char* k :
       {"throughput_kg_per_h", "torque_Nm", "drive_power_W", "specific_drive_power_J_per_g",
        "power_by_partner_W", "power_by_mechanism_W", "power_estimator_W", "energy_ledger_J", "thermocouples",
        "barrel_heat_flow_W", "barrel_heat_flow_thermocouples_W", "granule_outlet_T_mean_degC",
        "granule_feed_T_degC", "water_bath", "enthalpy_balance_W"})
    EXPECT_TRUE(s.contains(k)) << k;
  EXPECT_TRUE(fs::exists(out / "channel_temperature.csv"));  // granule temperature along the channel
  EXPECT_GT(s.at("throughput_kg_per_h").as_double(), 1.0);
  EXPECT_TRUE(s.at("feed_section").at("throughput_stationarity_kg_per_h").at("stationary").as_bool());
  const auto& st = s.at("stationarity");
  EXPECT_TRUE(st.at("stationary").as_bool()) << st.dump();
  EXPECT_LT(s.at("simulated_time_s").as_double(), st.at("limit_s").as_double()) << "stopped by itself";
  EXPECT_EQ(st.at("ended_by").as_string(), "stationary");
  EXPECT_GT(s.at("feed_section").at("residence_time").at("window_outlet_mass_share_hopper_fed").as_double(),
            0.9);
  EXPECT_EQ(s.at("thermocouples").as_array().size(), 6u);
  EXPECT_TRUE(s.at("heat").at("bridge").at("steady").as_bool());
  const auto& e = s.at("enthalpy_balance_W");
  EXPECT_LT(std::abs(e.at("residual_rel").as_double()), 0.02) << e.dump();
  // docs/physics/sanity-bounds.md: a few K to a few tens of K of granule heating; a cooled barrel takes heat
  // (Q_dot < 0); the bath rises by less than 2 K; the stored enthalpy stays below the dissipation
  const double dT = s.at("granule_outlet_T_mean_degC").as_double() - s.at("granule_feed_T_degC").as_double();
  EXPECT_GT(dT, 1.0);
  EXPECT_LT(dT, 40.0);
  EXPECT_LT(e.at("Q_dot").as_double(), 0.0);
  EXPECT_LT(e.at("m_dot_dh").as_double(), e.at("W_diss").as_double());
  const auto& w = s.at("water_bath");
  const double rise = w.at("T_mix_degC").as_double() - w.at("T_water0_degC").as_double();
  EXPECT_GT(rise, 0.0);
  EXPECT_LT(rise, 2.0);
  // Bit-identical to the stored reference (tests/data/regression/quickstart.txt): summary, run.h5, CSVs.
  const gt::test::Result cmp = gt::test::compare_with_reference(out, "quickstart");
  EXPECT_EQ(cmp.code, 0) << cmp.output;
  fs::remove_all(out);
}
