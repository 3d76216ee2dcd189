// SPDX-License-Identifier: MIT
// The feed-section run's scenario state (feed/src/run.cpp): the outlet log's Departure, the partner classes
// of the dissipation split, and FeedState, every loop variable that the DEM checkpoint does not hold. The
// checkpoint writes and reads it (feed/src/checkpoint.cpp), the insertion, the contact samples and the
// answers work on it (feed/src/insertion.cpp, feed/src/segments.cpp, feed/src/answers.cpp).
#pragma once

#include <array>
#include <vector>

#include "granutherm/dem/system.hpp"
#include "granutherm/feed/stationarity.hpp"

namespace gt::feed {

// One granule that left through the outlet.
struct Departure {
  long long id;  // a pellet's: its first sphere's
  double mass_kg, time_s, x, y, z, entered_s;
  bool prefilled;
  double T_K;  // temperature on leaving (heat), NaN without heat
};

// partner classes of the split: granule, barrel (incl. grooves, hopper rim, outlet flange), root, flight,
// end plate, hopper, outlet plate
enum Cls { kGranule, kBarrel, kRoot, kFlight, kEndPlate, kHopper, kPlate, kNumCls };

// Everything of the scenario that the DEM checkpoint does not hold and that later steps or the answers
// depend on: the clocks, the feed's ids, the outlet log, the measurement accumulators. A restart
// restores it with the System and the samplers (docs/restart.md); a member added here must be added to
// write_state/read_state in feed/src/checkpoint.cpp (and kFeedVersion bumped).
struct FeedState {
  double next_frame = 0.0, next_series = 0.0, next_sample = 0.0, next_insert = 0.0, next_checkpoint = 0.0;
  double next_heat_window = 0.0;  // end of the current coupling window (heat)
  long long next_id = 0, prefilled = 0,
            inserted = 0;       // ids are sphere ids; prefilled: next_id after the fill
  std::vector<double> entered;  // by sphere id: insertion time, < 0 for granules of the initial fill
  std::vector<Departure> departed;
  long long left_total = 0;
  bool measuring = false;
  dem::EnergyLedger at_start;
  double t_start = 0.0;
  std::vector<std::array<double, kNumCls>> seg_diss;
  // estimator classes: 0 barrel, 1 screw (root + flight), 2 granule; sums over samples of P = mean v mean F X
  std::vector<std::array<double, 3>> seg_est;
  std::vector<double> seg_stress, seg_fill;
  long long samples = 0;
  // torque by stationarity bin, binned for a window ending at binned_until: a run extended on restart
  // re-bins them (the mass bins come from the outlet log at the end)
  std::vector<double> bin_torque;
  std::vector<long long> bin_steps;
  double binned_until = 0.0;
  double torque_sum = 0.0, zone_force_sum = 0.0;  // zone_force_sum: the plate's force with the plate
  long long torque_steps = 0;
  double plate_gap_sum = 0.0;  // the plate's opening beyond its seat, summed over the window's steps [m]
  double plate_gap_max = 0.0;  // [m]
  long long plate_closed_steps = 0;  // steps with the plate on its seat
  double spin_sum = 0.0;  // sum over samples of the granules' mean angular speed in the barrel [rad/s]
  double mass_left_window = 0.0;
  double particle_steps = 0.0;  // DEM cost
  // whole screw revolutions (stationarity.hpp), boundaries at measure_after + k t_rev: the closed ones, and
  // the open one's sums since rev_start
  std::vector<Revolution> revolutions;
  long long next_rev = 0;  // k of the open revolution's end
  double rev_start = 0.0, rev_mass_out = 0.0, rev_holdup_start = 0.0, rev_drive_start = 0.0;
  double rev_torque_sum = 0.0, rev_force_sum = 0.0, rev_gap_sum = 0.0;
  long long rev_steps = 0;
  // feed_run.until: stationary: the window opens at the next iteration (settled, or the limit is near),
  // the run has reached its answer (stop), the window's first revolution, why the window opened
  bool open_due = false, reached = false;
  long long window_rev = -1;
  int opened_by = 0;  // WindowOpened
  // a warm start (--start-from): the simulated time of the state it started from (the run's clocks count
  // from it; 0 for a fresh run), and the screw's turn: omega t + phase offset, continuous across it
  double t_origin = 0.0;
  long long fill_granules = 0;  // granules of the initial fill (a warm start: in the machine at its start)
  double screw_omega = 0.0, screw_phase_offset = 0.0;
};

/// Why the measurement window opened: at measure_after (until: duration), because the moving window of
/// revolutions was steady, or because the limit left no more time to wait.
enum WindowOpened { kOpenedAtTime = 0, kOpenedSteady = 1, kOpenedAtLimit = 2 };

/// Granules in the machine: free spheres and rigid bodies (pellets).
inline long long granules_in(const dem::System& sys) {
  const dem::RigidBodies& b = sys.bodies();
  if (b.empty()) return static_cast<long long>(sys.particles().size());
  long long body_spheres = 0;
  for (int k = 0; k < b.size(); ++k) body_spheres += b.sphere_count(k);
  return static_cast<long long>(sys.particles().size()) - body_spheres + b.size();
}

}  // namespace gt::feed
