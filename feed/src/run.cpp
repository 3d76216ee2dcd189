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
#include "granutherm/feed/run.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numbers>
#include <string>

#include "feed_section.hpp"

namespace gt::feed {

namespace detail {

FeedSection::FeedSection(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress,
                         StepBudget* budget, const FeedCheckpoints& checkpoints)
    : c(c),
      out(out),
      progress(progress),
      budget(budget),
      checkpoints(checkpoints),
      restarting(!checkpoints.restart_from.empty()),
      write_checkpoints(checkpoints.write && !budget),
      warm(!checkpoints.start_from.empty()),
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
  warm_start();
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
  screw_provider = std::make_shared<ScrewBarrelWalls>(geo);
  sw = add_screw_barrel(sys, screw_provider, {barrel_mat, screw_mat, screw_mat, end_mat});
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
  auto hopper_wall = [&](dem::Vec3 point, dem::Vec3 normal, const char* name, double from,
                         double max_abs_x = 1e300) {
    dem::Wall w = dem::Wall::plane(point, normal, hopper_mat, name);
    // outside the bore radius, and with the centre within the hopper's length: a hopper granule never has its
    // centre beyond the front wall's plane z = L_open, while a granule in a groove downstream (rho > R_b too,
    // above the axis) or in the plate's gap does
    w.mask = {.outside_radius = from, .max_z = L_open, .max_abs_x = max_abs_x};
    hopper_walls.push_back(sys.add_wall(w));
  };
  hopper_wall({half_w, 0, 0}, {-1, 0, 0}, "hopper_side_right", side_from);
  hopper_wall({-half_w, 0, 0}, {1, 0, 0}, "hopper_side_left", side_from);
  // the back and front walls span the window's chord only: a granule in a groove of the bore beside the
  // window (outside the bore radius, above the axis) is not in the hopper
  hopper_wall({0, 0, 0}, {0, 0, 1}, "hopper_back", Rb, half_w);
  hopper_wall({0, 0, L_open}, {0, 0, -1}, "hopper_front", front_from, half_w);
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
  const std::string& fill = c.text("feed_run.initial_fill");
  const FillChannel channel{
      .bore_radius = Rb, .root_radius = Rs, .z_out = plate ? z_seat : z_out, .area = derived.channel_area_m2};
  if (!restarting && !warm && fill == "channel") fill_channel(sys, geo, channel, source, st, heat.get());
  if (!restarting && !warm && fill == "compacted") compact_channel(sys, geo, channel, source, st, heat.get());
  st.prefilled = st.next_id;
  st.fill_granules = st.prefilled / source.spheres_per_granule();
  layer = hopper_layer(Rb, fill_level, half_w, L_open, extent);
  if (!restarting && !warm) flood_feed(sys, layer, source, st, heat.get());
}

void FeedSection::start_output() {
  out.set_meta("time_step_s", ts.chosen_s);
  out.set_meta("rayleigh_time_step_s", ts.rayleigh_s);
  out.write_static({barrel_mesh(Rb, 0.0, z_seat, fg.hopper)});
}

// The loop's clocks, its axial segments and stationarity bins, the checkpoint file.
void FeedSection::set_clocks() {
  t_end = feed_run_duration(c), t_measure = c.si("feed_run.measure_after");
  st.screw_omega = geo.omega();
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
  // whole revolutions, their ends at measure_after + k t_rev (the first from t = 0 is left out when partial)
  until_stationary = c.text("feed_run.until") == "stationary";
  criteria = {.revolutions = static_cast<int>(c.integer("feed_run.stationarity.revolutions")),
              .holdup_change = c.si("feed_run.stationarity.holdup_change"),
              .holdup_change_per_revolution = c.si("feed_run.stationarity.holdup_change_per_revolution"),
              .throughput_std_error = c.si("feed_run.stationarity.throughput_std_error"),
              .drive_power_std_error = c.si("feed_run.stationarity.drive_power_std_error")};
  t_rev = 2.0 * std::numbers::pi / std::abs(geo.omega());
  st.next_rev = static_cast<long long>(std::floor(-t_measure / t_rev)) + 1;
  if (!(revolution_end(st.next_rev) > 0.5 * cfg.dt)) ++st.next_rev;
  st.rev_holdup_start = holdup_mass();
  st.binned_until = t_end;
  st.next_sample = sample_dt, st.next_insert = insert_dt;
  st.next_heat_window = heat ? heat->interval_s() : 0.0;
  checkpoint_dt = c.si("numerics.checkpoint_interval");
  st.next_checkpoint = checkpoint_dt;
  checkpoint_file = feed_checkpoint_path(out.directory());
}

// 7. Restart: the checkpoint's System, samplers and FeedState replace the fresh ones (the clocks of a
// warm-started run count from its origin, the screw turns on with its phase offset).
void FeedSection::restart() {
  if (!restarting) return;
  FeedCheckpoint k = read_feed_checkpoint(checkpoints.restart_from, c, sys, sizes, places, st,
                                          c.si("feed_run.measure_after"), feed_run_duration(c), heat.get());
  sys = std::move(*k.sys);
  sizes = k.sizes, places = k.places;
  st = std::move(k.state);
  t_end = st.t_origin + feed_run_duration(c), t_measure = st.t_origin + c.si("feed_run.measure_after");
  window_len = t_end - t_measure;
  screw_provider->set_phase_offset(st.screw_phase_offset);
}

// 7. Warm start (docs/restart.md#warm-start): another run's granular state at this case's operating point.
// The granules in the machine are this run's initial fill, the clocks count from the state's time t0, the
// screw turns on from where it stood (phase continuous at t0), the outlet pushes with this case's force;
// heat, if any, starts afresh with every granule at the initial temperature.
void FeedSection::warm_start() {
  if (!warm) return;
  FeedCheckpoint k = read_warm_start(checkpoints.start_from, c, sys, sizes, places);
  sys = std::move(*k.sys);
  sizes = k.sizes, places = k.places;
  const FeedState& old = k.state;
  const double t0 = sys.time();
  st.t_origin = t0;
  st.screw_phase_offset = old.screw_omega * t0 + old.screw_phase_offset - geo.omega() * t0;
  screw_provider->set_phase_offset(st.screw_phase_offset);
  st.next_id = old.next_id, st.prefilled = old.next_id, st.inserted = 0;
  st.entered.assign(static_cast<size_t>(old.next_id), -1.0);
  st.fill_granules = granules_in(sys);
  clocks_from(t0);
  if (heat) {  // every granule in the machine gets its node at the initial temperature
    const auto& p = sys.particles();
    for (size_t i = 0; i < p.size(); ++i)
      if (p.body[i] < 0) heat->add_granule(p.id[i], p.mass[i], false);
    const dem::RigidBodies& b = sys.bodies();
    for (int g = 0; g < b.size(); ++g)
      heat->add_granule(b.first_sphere_id(g), b.mass(g), false, b.sphere_count(g));
    heat->start_at(t0);
  }
  sys.reset_contact_dissipation();  // the old run's, not yet harvested
  set_outlet(t0 + ramp);            // this case's full force at once
}

// The loop's clocks from t0 on (a warm start): the window, the limit, the first frame, row, sample,
// insertion, checkpoint, heat window and revolution.
void FeedSection::clocks_from(double t0) {
  t_end = t0 + feed_run_duration(c), t_measure = t0 + c.si("feed_run.measure_after");
  window_len = t_end - t_measure;
  st.binned_until = t_end;
  st.next_frame = t0, st.next_series = t0, st.next_sample = t0 + sample_dt, st.next_insert = t0 + insert_dt;
  st.next_checkpoint = t0 + checkpoint_dt;
  st.next_heat_window = heat ? t0 + heat->interval_s() : 0.0;
  st.next_rev = static_cast<long long>(std::floor((t0 - t_measure) / t_rev)) + 1;
  if (!(revolution_end(st.next_rev) > t0 + 0.5 * cfg.dt)) ++st.next_rev;
  st.rev_start = t0, st.rev_holdup_start = holdup_mass();
  const auto& l = sys.ledger();
  st.rev_drive_start = l.wall_work.at(sw.screw_root) + l.wall_work.at(sw.screw_flight);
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

}  // namespace detail

using detail::FeedSection;

double feed_run_duration(const config::ResolvedCase& c) {
  return c.si("feed_run.duration");
}

io::Json run_feed_section(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress,
                          StepBudget* budget, const FeedCheckpoints& checkpoints) {
  return FeedSection(c, out, progress, budget, checkpoints).run();
}

}  // namespace gt::feed
