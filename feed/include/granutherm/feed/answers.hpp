// SPDX-License-Identifier: MIT
// The feed-section run's answers over the measurement window (FeedSection::answers, feed/src/run.cpp), the
// summary.json keys of docs/design.md#summary-keys: throughput, torque and drive power, the dissipation split
// by partner and mechanism, the seed paper's estimator, the window's energy ledger (a check, never forced to
// zero), the feed_section block (stationarity of throughput and torque, outlet-zone force, DEM cost,
// residence times, the axial segments), the block-flow baseline and, with heat, the heat answers. Also the
// outlet log OUT/outlet_granules.csv.
#pragma once

#include <cstddef>
#include <filesystem>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/dem/material.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/feed/from_case.hpp"
#include "granutherm/feed/screw_walls.hpp"
#include "granutherm/feed/segments.hpp"
#include "granutherm/feed/state.hpp"
#include "granutherm/feed/stationarity.hpp"
#include "granutherm/io/json.hpp"

namespace gt::coupling {
class FeedHeat;  // coupling/feed_heat.hpp
}  // namespace gt::coupling

namespace gt::feed {

using coupling::FeedHeat;

/// Mean and its standard error of a binned rate: first half of the bins against the second.
struct Stationarity {
  double mean = 0.0, first = 0.0, second = 0.0, std_error = 0.0;
  bool stationary = false;
};
Stationarity stationarity(const std::vector<double>& bins);

/// The q-quantile of v, linear between order statistics (0 for none).
double quantile(std::vector<double> v, double q);

/// What the answers need of the run's set-up (steps 1-4 and the loop's clocks).
struct FeedAnswerSetup {
  const FeedGeometry& geometry;
  const ScrewBarrelGeometry& screw;  ///< its signed omega(): the screw's one angular speed [rad/s]
  const dem::TimeStepInfo& time_step;
  const ScrewDerived& derived;  ///< channel_area_m2: the zone's area, annulus_area_m2: the plate's
  const ScrewWalls& walls;
  const std::vector<int>& hopper_walls;
  const FeedSegments& segments;
  double back_pressure = 0.0;  ///< outlet.back_pressure p [Pa]
  double back_force = 0.0;     ///< the outlet's set force p A [N] (back_pressure_force, feed/from_case.hpp)
  double binned_window = 0.0;  ///< feed_run.duration - feed_run.measure_after: the stationarity bins' window
  size_t bins = 0;             ///< numerics.feed.stationarity_bins
  const char* shape = "sphere";     ///< granules.shape
  int spheres_per_granule = 1;      ///< ids per granule (pellets: one per sphere)
  int plate_wall = -1;              ///< the outlet plate's DEM wall (back_pressure_by: plate), else -1
  StationarityCriteria criteria{};  ///< feed_run.stationarity
  bool until_stationary = false;    ///< feed_run.until: stationary
  double limit_s = 0.0;             ///< feed_run.duration
  double revolution_s = 0.0;        ///< one screw revolution
};

/// The verdict over the whole revolutions of the measurement window (none before it opens).
StationarityVerdict window_verdict(const FeedAnswerSetup& setup, const FeedState& st);

/// The summary's `stationarity` block (every criterion, each revolution) and the answers' standard errors
/// (feed/src/stationarity_json.cpp).
void add_stationarity(io::Json& s, const FeedAnswerSetup& setup, const FeedState& st);

/// The summary.json keys of the run; `loop_wall_s`: the wall time of the (timed) loop. Before the
/// measurement window (a step budget that ends early, bench b2) only the simulated time and the granule
/// count. With heat, adds its answers (feed_heat_answers.hpp), which write into `out_dir`.
io::Json feed_answers(const config::ResolvedCase& c, const FeedAnswerSetup& setup, const dem::System& sys,
                      const FeedState& st, double loop_wall_s, FeedHeat* heat,
                      const std::filesystem::path& out_dir);

/// The outlet log: one row per granule that left (kill-safe: replaced atomically); with heat the
/// temperature on leaving.
void write_outlet_log(const std::filesystem::path& file, const std::vector<Departure>& departed,
                      bool with_heat);

}  // namespace gt::feed
