// SPDX-License-Identifier: MIT
// The feed section (docs/physics/screw-geometry-and-block-flow.md, seed paper test stand): run_feed_section
// builds a FeedSection, which owns the run's state, and runs its time loop. Lab frame: y up (gravity -y),
// screw axis z, conveying toward +z from the closed end z = 0. The set-up (FeedSection's constructor), one
// member function a step:
//   1. empty_system: materials_and_time_step (materials, granule sizes, the samplers, the time step),
//      read_lengths (radii, outlet plane, the plate's seat, hopper, back pressure), the System's box;
//   2. add_screw_and_barrel: the analytic screw and barrel as four DEM walls;
//   3. add_hopper: vertical walls on the opening's edges, clipped to outside the bore, and a lid;
//   4. add_outlet, by outlet.back_pressure_by; the back-pressure force p A once (back_force,
//      back_pressure_force in feed/src/from_case.cpp); set_outlet ramps it. zone: the outlet plane
//      z_out = z_end - d_max, one granule diameter before the flight's end (pellets: the diameter of their
//      bounding sphere); the back-pressure zone [z_out - zone_length, z_out), whose granules share the axial
//      force -p A_channel by mass (A_channel: the annulus less the flight; pellets by their centre of mass);
//      granules whose centre (of mass) passes z_out leave and are logged. plate: a flight-free chamber after
//      the flight's end, the bore ending in the barrel's flange at z_seat; a servo plane (the plate) seated
//      there, pushed upstream with p pi (R_b^2 - R_s^2); granules leave through the gap between plate and
//      flange (docs/feed-section.md);
//   5. add_heat (optional): granule nodes, the barrel's finite-volume model, the screw, thermocouples;
//   6. initial_fill: the channel starts empty or filled (a loose random sequential addition), the hopper is
//      flood-fed by overlap-free insertion of granules at rest up to the fill level (feed/src/insertion.cpp);
//      start_output, set_clocks: the output's metadata and mesh; the loop's clocks, segments and bins;
//   7. restart: the checkpoint's System, samplers and FeedState replace the fresh ones.
// The time loop (run), one member function a step, in this order:
//   1. checkpoint_or_stop; 2. open_window (from `measure_after` on); 3. write_frame; 4. remove_departed:
//      granules past the outlet leave, logged (the removed mass gives the throughput and its stationarity);
//   5. insert: the flood feed; 6. step, the outlet's force ramped; 7. measure: the torque every step;
//      sample: contacts (power by segment, the seed's estimator, barrel normal stress, fill:
//      feed/src/segments.cpp); 8. close_heat_window; 9. write_series, report_progress.
// Then finish (the last, partial heat window, the last frame, the outlet log) and answers:
// docs/design.md#summary-keys, the window's energy ledger (a check, never forced to zero), block flow
// (feed/src/answers.cpp). Checkpoints (docs/restart.md, feed/src/checkpoint.cpp): the System, the two
// samplers and the FeedState (every loop variable, feed/state.hpp) in OUT/checkpoint.bin, at the top of an
// iteration every numerics.checkpoint_interval, at the end and on SIGINT/SIGTERM; a restart builds set-up
// steps 1-5 as a fresh run does, skips the initial fill and the first flood feed, restores the three and
// continues the loop.
#include "granutherm/feed/run.hpp"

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
#include "granutherm/feed/screw_geometry.hpp"
#include "granutherm/feed/screw_walls.hpp"
#include "granutherm/feed/segments.hpp"
#include "granutherm/feed/state.hpp"

namespace gt::feed {

using namespace gt::coupling;  // the DEM <-> heat layer below: FeedHeat, dem_from_case, granule frames

namespace {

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
  void save_checkpoint();

  // the run's context
  const config::ResolvedCase& c;
  io::RunOutput& out;
  Progress* progress;
  StepBudget* budget;
  const FeedCheckpoints& checkpoints;
  const bool restarting, write_checkpoints;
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
  double window_len = 0.0, checkpoint_dt = 0.0;
  std::filesystem::path checkpoint_file;
  FeedState st;
  // DEM cost: particle-steps (st.particle_steps) and wall time of the loop (of the timed steps for a step
  // budget)
  std::chrono::steady_clock::time_point loop_start;
  long long step0 = 0;
};

FeedSection::FeedSection(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress,
                         StepBudget* budget, const FeedCheckpoints& checkpoints)
    : c(c),
      out(out),
      progress(progress),
      budget(budget),
      checkpoints(checkpoints),
      restarting(!checkpoints.restart_from.empty()),
      write_checkpoints(checkpoints.write && !budget),
      fg(read_feed_geometry(c)),
      geo(fg.screw, fg.grooves, fg.hopper, fg.flange),
      plate(fg.plate),
      sys(empty_system()) {
  add_screw_and_barrel();
  add_hopper();
  add_outlet();
  add_heat();
  initial_fill();
  start_output();
  set_clocks();
  restart();
}

// 1. The System before its walls: materials, granule sizes, time step, the scenario's lengths, the box.
dem::System FeedSection::empty_system() {
  materials_and_time_step();
  read_lengths();
  cfg = read_system_numerics(c, model, ts.chosen_s, pellets ? 2.0 * r_small : d_min);
  const double margin = 2.0 * extent;
  const double Rx = Rb + groove_depth + margin;
  cfg.box.lo = {-Rx, -Rx, -margin};
  cfg.box.hi = {Rx, Rb + hopper_h + margin,
                plate ? z_seat + fg.plate_max_opening_m + margin : z_out + 2.0 * margin};
  cfg.gravity = {0.0, -c.si("gravity"), 0.0};
  return dem::System(cfg, mats.table);
}

void FeedSection::materials_and_time_step() {
  mats = read_dem_materials(c);
  granule_mat = mats.at(c.text("granules.material"));
  wall_mats = read_feed_wall_materials(c);
  barrel_mat = wall_mats.barrel;
  screw_mat = wall_mats.screw;
  end_mat = wall_mats.end_plate;
  hopper_mat = wall_mats.hopper;
  model = read_contact_model(c);
  d_mean = c.si("granules.diameter");
  d_min = d_mean * (1.0 - c.si("granules.diameter_limit"));
  d_max = d_mean * (1.0 + c.si("granules.diameter_limit"));
  tmpl = read_granule_template(c);
  pellets = tmpl.kind != dem::ClumpTemplate::Kind::sphere;
  const FeedTimeStep feed_step = feed_time_step(c);
  r_small = feed_step.smallest_radius_m;
  try {
    geo.check_sphere_radius(r_small);
  } catch (const std::invalid_argument& e) {
    c.fail("screw.flight_clearance", e.what());
  }
  rho_g = mats.table[granule_mat].density;
  derived = derived_quantities(fg.screw, rho_g, mats.table[granule_mat].shear_modulus);
  ts = feed_step.step;
  const auto seed = static_cast<uint64_t>(c.integer("numerics.seed"));
  sizes = dem::NormalSampler(seed), places = dem::NormalSampler(seed ^ 0x9e3779b97f4a7c15ULL);
  const double sd = c.si("granules.diameter_sd") * d_mean;
  source.material = granule_mat, source.d_mean = d_mean, source.sd = sd;
  source.d_min = d_min, source.d_max = d_max;
  source.pellet = pellets ? &tmpl : nullptr, source.density = rho_g;
  extent = source.extent_max();
}

// The radii, the outlet plane and the plate's seat, the hopper's sizes, the back pressure.
void FeedSection::read_lengths() {
  Rb = geo.bore_radius(), Rs = geo.root_radius();
  z_end = fg.screw.z_end_m, L_open = fg.hopper.z_end_m;
  zone_len = plate ? 0.0 : c.si("outlet.zone_length");
  z_out = z_end - extent;
  z_seat = plate ? fg.flange.z_m : z_end;
  if (!plate && !(zone_len < z_out - L_open))
    c.fail("outlet.zone_length",
           fmt::format("must be shorter than the screw after the hopper opening less one granule diameter "
                       "({:g} mm)",
                       (z_out - L_open) * 1e3));
  p_back = c.si("outlet.back_pressure");
  annulus = derived.channel_area_m2;
  groove_depth = fg.grooves.kind == GrooveKind::none ? 0.0 : fg.grooves.depth_m;
  hopper_h = c.si("hopper.height"), fill_level = c.si("hopper.fill_level");
  half_w = Rb * std::sin(fg.hopper.half_angle_rad);
}

// 2. The screw and the barrel as four DEM walls.
void FeedSection::add_screw_and_barrel() {
  sw = add_screw_barrel(sys, geo, {barrel_mat, screw_mat, screw_mat, end_mat});
}

// Drive torque [N m] in the screw's turning sense: the granules' torque on root and flights, reversed.
double FeedSection::drive_torque() const {
  const double turn = geo.omega() < 0.0 ? -1.0 : 1.0;
  return -turn * (sys.wall_torque(sw.screw_root, {0, 0, 1}, {0, 0, 0}) +
                  sys.wall_torque(sw.screw_flight, {0, 0, 1}, {0, 0, 0}));
}

// 3. Hopper: side walls x = +-half_w, end walls z = 0 and z = L_open, all acting only above the bore;
// a lid at the hopper's top.
void FeedSection::add_hopper() {
  // A rounded edge: the planes act from the fillet's tangent lines
  // (docs/screw-geometry.md#rounded-hopper-edge); the back wall meets the end plate in one plane (no edge
  // there).
  const bool rounded = fg.hopper.edge_radius_m > 0.0;
  const double side_from = rounded ? geo.hopper_side_wall_radius() : Rb;
  const double front_from = rounded ? geo.hopper_end_wall_radius() : Rb;
  auto hopper_wall = [&](dem::Vec3 point, dem::Vec3 normal, const char* name, double from) {
    dem::Wall w = dem::Wall::plane(point, normal, hopper_mat, name);
    w.mask = {.outside_radius = from, .max_z = z_end};  // not in the plate's gap, outside the bore radius too
    hopper_walls.push_back(sys.add_wall(w));
  };
  hopper_wall({half_w, 0, 0}, {-1, 0, 0}, "hopper_side_right", side_from);
  hopper_wall({-half_w, 0, 0}, {1, 0, 0}, "hopper_side_left", side_from);
  hopper_wall({0, 0, 0}, {0, 0, 1}, "hopper_back", Rb);
  hopper_wall({0, 0, L_open}, {0, 0, -1}, "hopper_front", front_from);
  hopper_walls.push_back(
      sys.add_wall(dem::Wall::plane({0, Rb + hopper_h, 0}, {0, -1, 0}, hopper_mat, "hopper_lid")));
}

// 4. Outlet: the back-pressure zone, or the plate: a servo plane z = z_p >= z_seat across the bore,
// pushed upstream with the ramped p x pi (R_b^2 - R_s^2) (option 1 of
// docs/physics/screw-geometry-and-block-flow.md#back-pressure-options; a massless plate with viscous damping
// F_set / v_max, dem::Wall servo), stopped by its seat and its travel limit.
void FeedSection::add_outlet() {
  plate_area = derived.annulus_area_m2;
  back_force = back_pressure_force(fg, derived, p_back);
  if (plate)
    plate_wall = sys.add_wall(dem::Wall::plane({0, 0, z_seat}, {0, 0, -1}, wall_mats.plate, "outlet_plate")
                                  .with_servo(back_force, fg.plate_max_speed_m_s)
                                  .with_servo_stops(-(z_seat + fg.plate_max_opening_m), -z_seat));
  const double zone_volume = annulus * zone_len;
  // zone_force full: no fill limit and no release (OutletZone: 0 switches each off), the sum is p x A
  const bool zone_full = c.text("outlet.zone_force") == "full";
  mass_full = zone_full ? 0.0 : c.si("numerics.feed.zone_full_solid_fraction") * rho_g * zone_volume;
  release = zone_full ? 0.0 : c.si("numerics.feed.zone_release_speed");
  ramp = c.si("numerics.feed.pressure_ramp_time");
  if (!plate) {  // the zone: a force hook on the engine (outlet_zone.hpp)
    zone = std::make_shared<OutletZoneForce>(OutletZone{});
    sys.add_force_hook(zone);
  }
  set_outlet(0.0);
}

// The outlet's force at time t, ramped up over numerics.feed.pressure_ramp_time. The zone's -f p_back annulus
// is its own product ((-f) p_back) annulus, which -f back_force would round differently during the ramp.
void FeedSection::set_outlet(double t) {
  const double f = ramp > 0.0 ? std::min(1.0, t / ramp) : 1.0;
  if (plate) {  // the servo needs a target > 0: the ramp starts at 1e-3 of the force
    sys.wall_mutable(plate_wall).servo_target_force = std::max(f, 1e-3) * back_force;
    return;
  }
  zone->set_zone({.z_begin = z_out - zone_len,
                  .z_end = z_out,
                  .force_z = -f * p_back * annulus,
                  .mass_full = mass_full,
                  .release_speed = release});
}

// The outlet's work on the granules so far, reversed [J]: the plate's, or the zone's.
double FeedSection::outlet_work() const {
  const auto& l = sys.ledger();
  return plate ? -l.wall_work.at(plate_wall) : -l.hook_work;
}

// 5. Heat (optional): granule nodes, the barrel's finite-volume model, the screw, thermocouples.
void FeedSection::add_heat() {
  if (!c.has_section("heat")) return;
  heat = std::make_unique<FeedHeat>(c, FeedHeatGeometry{.bore_radius = Rb,
                                                        .root_radius = Rs,
                                                        .barrel_length = z_seat,
                                                        .outlet_z = plate ? z_seat : z_out,
                                                        .barrel_wall = sw.barrel,
                                                        .root_wall = sw.screw_root,
                                                        .flight_wall = sw.screw_flight});
}

// 6. Initial fill: random sequential addition in the channel (and the plate's chamber), a loose start that
// the pressure compacts (fill_channel); then the hopper's first flood feed: granules at rest in a layer under
// the fill level, wherever they do not overlap.
void FeedSection::initial_fill() {
  if (!restarting && c.text("feed_run.initial_fill") == "channel")
    fill_channel(sys, geo,
                 {.bore_radius = Rb,
                  .root_radius = Rs,
                  .z_out = plate ? z_seat : z_out,
                  .area = derived.channel_area_m2},
                 source, st, heat.get());
  st.prefilled = st.next_id;
  layer = hopper_layer(Rb, fill_level, half_w, L_open, extent);
  if (!restarting) flood_feed(sys, layer, source, st, heat.get());
}

void FeedSection::start_output() {
  out.set_meta("time_step_s", ts.chosen_s);
  out.set_meta("rayleigh_time_step_s", ts.rayleigh_s);
  out.write_static({barrel_mesh(Rb, 0.0, z_seat, fg.hopper)});
}

// The loop's clocks, its axial segments and stationarity bins, the checkpoint file.
void FeedSection::set_clocks() {
  t_end = feed_run_duration(c), t_measure = c.si("feed_run.measure_after");
  frame_dt = c.si("output.frame_interval"), series_dt = c.si("output.timeseries_interval");
  sample_dt = c.si("numerics.feed.sample_interval");
  insert_dt = c.si("numerics.feed.insertion_interval");
  seg = plate ? feed_segments(fg.screw.lead_m, static_cast<int>(c.integer("numerics.feed.segments_per_lead")),
                              z_seat, derived.channel_area_m2, z_end, plate_area)
              : feed_segments(fg.screw.lead_m, static_cast<int>(c.integer("numerics.feed.segments_per_lead")),
                              z_out, derived.channel_area_m2);
  nbins = static_cast<size_t>(c.integer("numerics.feed.stationarity_bins"));
  window_len = t_end - t_measure;
  st.seg_diss.assign(static_cast<size_t>(seg.count), std::array<double, kNumCls>{});
  st.seg_est.assign(static_cast<size_t>(seg.count), std::array<double, 3>{});
  st.seg_stress.assign(static_cast<size_t>(seg.count), 0.0),
      st.seg_fill.assign(static_cast<size_t>(seg.count), 0.0);
  st.bin_torque.assign(nbins, 0.0), st.bin_steps.assign(nbins, 0);
  st.binned_until = t_end;
  st.next_sample = sample_dt, st.next_insert = insert_dt;
  st.next_heat_window = heat ? heat->interval_s() : 0.0;
  checkpoint_dt = c.si("numerics.checkpoint_interval");
  st.next_checkpoint = checkpoint_dt;
  checkpoint_file = feed_checkpoint_path(out.directory());
}

// 7. Restart: the checkpoint's System, samplers and FeedState replace the fresh ones.
void FeedSection::restart() {
  if (!restarting) return;
  FeedCheckpoint k =
      read_feed_checkpoint(checkpoints.restart_from, c, sys, sizes, places, st, t_measure, t_end, heat.get());
  sys = std::move(*k.sys);
  sizes = k.sizes, places = k.places;
  st = std::move(k.state);
}

// Checkpoints: the System, the samplers and the FeedState, at the top of an iteration (docs/restart.md).
void FeedSection::save_checkpoint() {
  write_feed_checkpoint(checkpoint_file, c, sys, sizes, places, st, heat.get());
}

// Every contact's dissipation since the last reset is harvested (segment sums while measuring, heat), then
// reset: at every sample, and before granules leave (their contacts' share would be lost with them).
void FeedSection::harvest(bool estimate) {
  if (st.measuring) sample_contacts(sys, seg, sw, Rb, plate_wall, estimate, st);
  if (heat) heat->collect(sys);
  sys.reset_contact_dissipation();  // also keeps the record of ended contacts short
}

io::Json FeedSection::run() {
  loop_start = std::chrono::steady_clock::now();
  step0 = sys.step_count();
  while (more()) {
    // 1. a checkpoint (or the stop on a signal) at the top of an iteration, where a restart continues
    checkpoint_or_stop();
    // 2. the measurement window opens at measure_after
    open_window();
    // 3. a granule frame
    write_frame();
    // 4. granules past the outlet leave, 5. the flood feed: between steps, so that the ledger's state
    // (updated by the step) and its carried-in/out terms always describe the same granules
    remove_departed();
    insert();
    // 6. one step; the outlet's force ramps up
    step();
    // 7. the torque and the outlet every step while measuring, the contacts every sample interval;
    // 8. a heat window ends at a sample
    measure();
    if (sample()) close_heat_window();
    // 9. the time-series row and the progress line
    write_series();
    report_progress();
  }
  return answers(finish());
}

// Another step: until feed_run.duration, or the step budget's warm-up and timed steps.
bool FeedSection::more() {
  if (!budget) return sys.time() < t_end - 0.5 * cfg.dt;
  const long long done = sys.step_count() - step0;
  if (done == budget->warmup) {
    st.particle_steps = 0.0, loop_start = std::chrono::steady_clock::now();
    if (budget->profile) sys.set_step_profile(budget->profile);
  }
  return done < budget->warmup + budget->steps;
}

// 1. A checkpoint every numerics.checkpoint_interval; on SIGINT/SIGTERM one, then stop.
void FeedSection::checkpoint_or_stop() {
  if (stop_requested()) {
    if (write_checkpoints) save_checkpoint();
    throw Interrupted();
  }
  if (write_checkpoints && checkpoint_dt > 0.0 && sys.step_count() > step0 &&
      sys.time() >= st.next_checkpoint - 0.5 * cfg.dt) {
    while (st.next_checkpoint <= sys.time() + 0.5 * cfg.dt) st.next_checkpoint += checkpoint_dt;
    save_checkpoint();
  }
}

// 2. The measurement window opens.
void FeedSection::open_window() {
  if (st.measuring || !(sys.time() >= t_measure - 0.5 * cfg.dt)) return;
  st.measuring = true;
  st.at_start = sys.ledger();
  st.t_start = sys.time();
  if (heat) {  // a coupling window ends where the measurement starts
    heat->collect(sys);
    heat->advance(sys, false);
    heat->start_measuring();
  }
  sys.reset_contact_dissipation();
  st.next_sample = sys.time() + sample_dt;
}

// 3. A granule frame.
void FeedSection::write_frame() {
  if (!(sys.time() >= st.next_frame - 0.5 * cfg.dt)) return;
  write_granule_frame(out, sys, granule_temperatures());
  st.next_frame += frame_dt;
}

// 4. Granules past the outlet leave (logged); every step, so none passes the box's end. Zone: past the
// outlet plane. Plate: a centre beyond the seat and outside the bore radius, i.e. half way out through
// the gap between plate and flange (a pellet when any of its spheres is), before any sphere centre can
// leave the bore's radius (where the hopper's walls would act).
void FeedSection::remove_departed() {
  const auto& p = sys.particles();
  const double t = sys.time();
  const double leave_at = z_out;
  const double Rb2 = Rb * Rb;
  auto gone = [&](const dem::Vec3& x) {
    return plate ? x.z > z_seat && x.x * x.x + x.y * x.y >= Rb2 : x.z >= leave_at;
  };
  const dem::RigidBodies& bodies = sys.bodies();
  std::vector<char> body_gone(static_cast<size_t>(bodies.size()), 0);
  if (plate) {  // by any of its spheres
    for (size_t i = 0; i < p.size(); ++i)
      if (p.body[i] >= 0 && gone(p.x[i])) body_gone[static_cast<size_t>(p.body[i])] = 1;
  } else {  // by its centre of mass
    for (int b = 0; b < bodies.size(); ++b)
      if (gone(bodies.position(b))) body_gone[static_cast<size_t>(b)] = 1;
  }
  bool leaving = std::find(body_gone.begin(), body_gone.end(), 1) != body_gone.end();
  for (size_t i = 0; i < p.size() && !leaving; ++i) leaving = p.body[i] < 0 && gone(p.x[i]);
  if (leaving && (st.measuring || heat)) harvest(false);
  for (size_t i = 0; i < p.size(); ++i) {
    if (p.body[i] >= 0 || !gone(p.x[i])) continue;
    const long long id = p.id[i];
    const double T = heat ? heat->remove_granule(id) : std::numeric_limits<double>::quiet_NaN();
    st.departed.push_back(
        {id, p.mass[i], t, p.x[i].x, p.x[i].y, p.x[i].z, st.entered[id], st.entered[id] < 0.0, T});
    ++st.left_total;
    if (st.measuring) st.mass_left_window += p.mass[i];
    sys.remove_particle_at(static_cast<int>(i));
  }
  // pellets leave whole, logged once with the body's mass (remove_body keeps the order of the others
  // until the next step: body_gone's indices stay valid)
  for (int b = 0; b < bodies.size(); ++b) {
    const dem::Vec3 x = bodies.position(b);
    if (!body_gone[static_cast<size_t>(b)]) continue;
    const long long id = bodies.first_sphere_id(b);
    const double m = bodies.mass(b);
    const double T = heat ? heat->remove_granule(id) : std::numeric_limits<double>::quiet_NaN();
    st.departed.push_back({id, m, t, x.x, x.y, x.z, st.entered[id], st.entered[id] < 0.0, T});
    ++st.left_total;
    if (st.measuring) st.mass_left_window += m;
    sys.remove_body(b);
  }
}

// 5. The flood feed.
void FeedSection::insert() {
  if (!(sys.time() >= st.next_insert - 0.5 * cfg.dt)) return;
  flood_feed(sys, layer, source, st, heat.get());
  st.next_insert += insert_dt;
}

// 6. One DEM step; the outlet's force ramps up.
void FeedSection::step() {
  st.particle_steps += static_cast<double>(sys.particles().size());
  sys.step();
  const double t = sys.time();
  if (t <= ramp + cfg.dt) set_outlet(t);
}

// 7. While measuring, every step: the drive torque (also by stationarity bin), the outlet's force, the
// plate's opening.
void FeedSection::measure() {
  if (!st.measuring) return;
  const double t = sys.time();
  const double m = drive_torque();  // drive torque on the screw
  st.torque_sum += m, ++st.torque_steps;
  st.zone_force_sum += outlet_force();
  if (plate) {
    const double gap = plate_opening();
    st.plate_gap_sum += gap, st.plate_gap_max = std::max(st.plate_gap_max, gap);
    if (gap <= 0.0) ++st.plate_closed_steps;
  }
  const size_t b = std::min(nbins - 1, static_cast<size_t>((t - st.t_start) / window_len * nbins));
  st.bin_torque[b] += m, ++st.bin_steps[b];
}

// 7. Every sample interval: the contacts (true when it sampled).
bool FeedSection::sample() {
  if (!(sys.time() >= st.next_sample - 0.5 * cfg.dt)) return false;
  harvest(true);
  st.next_sample += sample_dt;
  return true;
}

// 8. A heat window ends at the first sample at or after its end (whole multiples of the sample interval).
void FeedSection::close_heat_window() {
  const double t = sys.time();
  if (!heat || !(t >= st.next_heat_window - 0.5 * cfg.dt)) return;
  heat->advance(sys, st.measuring);
  while (st.next_heat_window <= t + 0.5 * cfg.dt) st.next_heat_window += heat->interval_s();
}

// 9. The time-series row.
void FeedSection::write_series() {
  const double t = sys.time();
  if (!(t >= st.next_series - 0.5 * cfg.dt)) return;
  const auto& l = sys.ledger();
  io::TimeseriesRecord row{{"time", t},
                           {"granules", static_cast<double>(granules_in(sys))},
                           {"granules_left", static_cast<double>(st.left_total)},
                           {"torque_Nm", drive_torque()},
                           {"kinetic_J", l.kinetic + l.rotational},
                           {"dissipated_J", l.total_dissipated()},
                           {"drive_work_J", l.wall_work.at(sw.screw_root) + l.wall_work.at(sw.screw_flight)},
                           {"outlet_work_J", outlet_work()},
                           {"ledger_residual_J", l.residual()}};
  if (plate) {
    row.push_back({"outlet_plate_force_N", plate_push()});
    row.push_back({"outlet_plate_opening_mm", plate_opening() * 1e3});
  } else {
    row.push_back({"granules_in_outlet_zone", granules_in_zone()});
    row.push_back({"outlet_zone_force_N", outlet_zone_force()});
  }
  row.push_back({"measuring", st.measuring ? 1.0 : 0.0});
  if (heat) append_heat_columns(row, *heat);
  out.append_timeseries(row);
  st.next_series += series_dt;
}

void FeedSection::report_progress() {
  if (progress)
    progress->update(sys.time(), fmt::format("{} granules, {} left, torque {:.3g} N m", granules_in(sys),
                                             st.left_total, drive_torque()));
}

// After the loop: the last checkpoint, the last, partial heat window, the last frame, the outlet log;
// returns the loop's wall time [s].
double FeedSection::finish() {
  const double loop_wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - loop_start).count();
  if (budget) budget->timed_wall_s = loop_wall, budget->particle_steps = st.particle_steps;
  sys.set_step_profile(nullptr);
  if (write_checkpoints) save_checkpoint();  // a later run may extend this one (docs/restart.md)
  if (heat) {                                // the last, partial window
    heat->collect(sys);
    sys.reset_contact_dissipation();
    heat->advance(sys, st.measuring);
  }
  write_granule_frame(out, sys, granule_temperatures());
  write_outlet_log(out.directory() / "outlet_granules.csv", st.departed, heat != nullptr);
  return loop_wall;
}

// The answers over the measurement window (feed/src/answers.cpp).
io::Json FeedSection::answers(double loop_wall) {
  return feed_answers(c,
                      {.geometry = fg,
                       .screw = geo,
                       .time_step = ts,
                       .derived = derived,
                       .walls = sw,
                       .hopper_walls = hopper_walls,
                       .segments = seg,
                       .back_pressure = p_back,
                       .back_force = back_force,
                       .binned_window = window_len,
                       .bins = nbins,
                       .shape = dem::ClumpTemplate::kind_name(tmpl.kind),
                       .spheres_per_granule = source.spheres_per_granule(),
                       .plate_wall = plate_wall},
                      sys, st, loop_wall, heat.get(), out.directory());
}

}  // namespace

double feed_run_duration(const config::ResolvedCase& c) {
  return c.si("feed_run.duration");
}

io::Json run_feed_section(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress,
                          StepBudget* budget, const FeedCheckpoints& checkpoints) {
  return FeedSection(c, out, progress, budget, checkpoints).run();
}

}  // namespace gt::feed
