// SPDX-License-Identifier: MIT
// The feed-section run's state and its steps (feed/src/run.cpp: the set-up; feed/src/run_loop.cpp: the time
// loop and the answers). Internal to feed/.
#pragma once

#include <fmt/format.h>
#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <utility>
#include <vector>

#include "granutherm/common/error.hpp"
#include "granutherm/common/signals.hpp"
#include "granutherm/coupling/dem_from_case.hpp"
#include "granutherm/coupling/feed_heat.hpp"
#include "granutherm/coupling/feed_heat_answers.hpp"
#include "granutherm/coupling/granule_frames.hpp"
#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/feed/answers.hpp"
#include "granutherm/feed/barrel_mesh.hpp"
#include "granutherm/feed/checkpoint.hpp"
#include "granutherm/feed/from_case.hpp"
#include "granutherm/feed/insertion.hpp"
#include "granutherm/feed/outlet_zone.hpp"
#include "granutherm/feed/run.hpp"
#include "granutherm/feed/screw_geometry.hpp"
#include "granutherm/feed/screw_walls.hpp"
#include "granutherm/feed/segments.hpp"
#include "granutherm/feed/state.hpp"
#include "granutherm/feed/stationarity.hpp"

namespace gt::feed::detail {

using namespace gt::coupling;  // the DEM <-> heat layer below: FeedHeat, dem_from_case, granule frames

// The feed-section run: the System, the screw and barrel and their walls, the hopper's walls, the outlet
// (zone or plate), heat, the samplers, the FeedState, the output and the checkpoints. The constructor is the
// set-up, run() the time loop and the answers (the file comment lists both). The members keep the names the
// set-up's locals had.
class FeedSection {
 public:
  FeedSection(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress, StepBudget* budget,
              const FeedCheckpoints& checkpoints);
  FeedSection(const FeedSection&) = delete;  // `source` refers to the samplers and the template
  FeedSection& operator=(const FeedSection&) = delete;
  io::Json run();

 private:
  // the set-up, in this order
  dem::System empty_system();
  void materials_and_time_step();
  void read_lengths();
  void add_screw_and_barrel();
  void add_hopper();
  void add_outlet();
  void set_outlet(double t);
  void add_heat();
  void initial_fill();
  void start_output();
  void set_clocks();
  void restart();
  void warm_start();
  void clocks_from(double t_origin);
  // the time loop, in this order
  bool more();
  void checkpoint_or_stop();
  void open_window();
  void write_frame();
  void remove_departed();
  void insert();
  void step();
  void measure();
  bool sample();
  void close_heat_window();
  void close_revolution();
  void judge_revolutions();
  void write_series();
  void report_progress();
  double finish();
  io::Json answers(double loop_wall);
  // what the loop reads and does more than once
  double drive_torque() const;
  double plate_push() const { return plate ? sys.wall_force(plate_wall).z : 0.0; }  // granules on it [N]
  double plate_opening() const { return plate ? sys.wall(plate_wall).point.z - z_seat : 0.0; }
  double outlet_zone_force() const {
    return zone ? -zone->applied_force() : 0.0;
  }  // on its granules, reversed
  double granules_in_zone() const { return zone ? static_cast<double>(zone->granules()) : 0.0; }
  double outlet_force() const { return plate ? plate_push() : outlet_zone_force(); }  // [N]
  double outlet_work() const;
  std::vector<double> granule_temperatures() const {
    return heat ? heat->sphere_temperatures(sys) : std::vector<double>{};
  }
  void harvest(bool estimate);
  double holdup_mass() const;  // the granules in the machine [kg]
  double revolution_end(long long k) const { return t_measure + static_cast<double>(k) * t_rev; }
  void save_checkpoint();

  // the run's context
  const config::ResolvedCase& c;
  io::RunOutput& out;
  Progress* progress;
  StepBudget* budget;
  const FeedCheckpoints& checkpoints;
  const bool restarting, write_checkpoints;
  const bool warm;  // a warm start (--start-from)
  // 1. the geometry, materials, granule sizes, time step, lengths: everything the System is built from
  // (empty_system fills them in the System's initializer, so they are declared before it)
  const FeedGeometry fg;
  const ScrewBarrelGeometry geo;
  const bool plate;  // back pressure by the outlet plate, else by the zone
  DemMaterials mats;
  int granule_mat = 0;
  FeedWallMaterials wall_mats;
  int barrel_mat = 0, screw_mat = 0, end_mat = 0, hopper_mat = 0;
  dem::ContactModel model;
  double d_mean = 0.0, d_min = 0.0, d_max = 0.0;
  // pellets (multi-sphere rigid bodies) or spheres; the smallest sphere sets the clearance check, the time
  // step and the skin
  dem::ClumpTemplate tmpl;
  bool pellets = false;
  double r_small = 0.0;
  dem::TimeStepInfo ts;
  double rho_g = 0.0;
  ScrewDerived derived{};
  dem::NormalSampler sizes{0}, places{0};  // seeded by materials_and_time_step
  GranuleSource source{.sizes = sizes, .places = places};
  double extent = 0.0;  // d_max, or a pellet's bounding diameter
  double Rb = 0.0, Rs = 0.0, z_end = 0.0, L_open = 0.0, zone_len = 0.0;
  double z_out = 0.0;   // zone: the outlet plane, granules (their centres of mass) past it leave; the
                        // initial fill ends there
  double z_seat = 0.0;  // plate: its seat, the end of the bore; granules leave between plate and flange
  double p_back = 0.0;
  double annulus = 0.0;  // the channel's cross-section (flight subtracted)
  double groove_depth = 0.0, hopper_h = 0.0, fill_level = 0.0;
  double half_w = 0.0;  // half the window's chord
  dem::SystemConfig cfg;
  dem::System sys;
  // 2.-5. the walls, the outlet, heat
  std::shared_ptr<ScrewBarrelWalls> screw_provider;  // the analytic screw and barrel (its phase offset)
  ScrewWalls sw;
  std::vector<int> hopper_walls;
  double plate_area = 0.0;  // pi (R_b^2 - R_s^2)
  double back_force = 0.0;  // the back pressure's force p A [N]: zone p x annulus, plate p x plate_area
  int plate_wall = -1;
  std::shared_ptr<OutletZoneForce> zone;  // the back-pressure zone (zone outlet only)
  double mass_full = 0.0, release = 0.0, ramp = 0.0;
  std::unique_ptr<FeedHeat> heat;
  // 6. the flood feed's layer, the loop's clocks and segments, the output's checkpoint file
  HopperLayer layer;
  double t_end = 0.0, t_measure = 0.0, frame_dt = 0.0, series_dt = 0.0, sample_dt = 0.0, insert_dt = 0.0;
  FeedSegments seg;
  size_t nbins = 0;
  bool until_stationary = false;  // feed_run.until
  StationarityCriteria criteria;
  double t_rev = 0.0;  // one screw revolution [s]
  double window_len = 0.0, checkpoint_dt = 0.0;
  std::filesystem::path checkpoint_file;
  FeedState st;
  // DEM cost: particle-steps (st.particle_steps) and wall time of the loop (of the timed steps for a step
  // budget)
  std::chrono::steady_clock::time_point loop_start;
  long long step0 = 0;
};

}  // namespace gt::feed::detail
