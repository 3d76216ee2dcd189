// SPDX-License-Identifier: MIT
// The feed-section run's time loop and its answers (the steps are listed in feed/src/run.cpp's comment).
#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "feed_section.hpp"

namespace gt::feed::detail {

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
    // 10. a revolution ends: its record, and with until: stationary the verdict
    close_revolution();
    // 9. the time-series row and the progress line
    write_series();
    report_progress();
  }
  return answers(finish());
}

// Another step: until feed_run.duration, or the step budget's warm-up and timed steps.
bool FeedSection::more() {
  if (!budget) return !st.reached && sys.time() < t_end - 0.5 * cfg.dt;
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
  if (st.measuring) return;
  if (until_stationary ? !st.open_due : !(sys.time() >= t_measure - 0.5 * cfg.dt)) return;
  st.measuring = true;
  st.window_rev = static_cast<long long>(st.revolutions.size());
  if (!until_stationary) st.opened_by = kOpenedAtTime;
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
    st.rev_mass_out += p.mass[i];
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
    st.rev_mass_out += m;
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
  if (!warm && t <= ramp + cfg.dt) set_outlet(t);  // a warm start pushes with the full force from its start
}

// 7. While measuring, every step: the drive torque (also by stationarity bin), the outlet's force, the
// plate's opening.
void FeedSection::measure() {
  const double t = sys.time();
  const double m = drive_torque();  // drive torque on the screw
  const double force = outlet_force(), gap = plate_opening();
  st.rev_torque_sum += m, st.rev_force_sum += force, st.rev_gap_sum += gap, ++st.rev_steps;
  if (!st.measuring) return;
  st.torque_sum += m, ++st.torque_steps;
  st.zone_force_sum += force;
  if (plate) {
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

// 10. The end of a revolution (stationarity.hpp): its record (a first one that began before its start, at
// t = 0, is left out); with until: stationary, the verdict.
void FeedSection::close_revolution() {
  const double t = sys.time();
  if (!(t >= revolution_end(st.next_rev) - 0.5 * cfg.dt)) return;
  const auto& l = sys.ledger();
  const double drive = l.wall_work.at(sw.screw_root) + l.wall_work.at(sw.screw_flight);
  const double steps = static_cast<double>(std::max<long long>(st.rev_steps, 1));
  const Revolution r{.t_start = st.rev_start,
                     .t_end = t,
                     .mass_out = st.rev_mass_out,
                     .holdup_start = st.rev_holdup_start,
                     .holdup_end = holdup_mass(),
                     .torque = st.rev_torque_sum / steps,
                     .drive_work = drive - st.rev_drive_start,
                     .outlet_force = st.rev_force_sum / steps,
                     .plate_opening = st.rev_gap_sum / steps};
  if (std::abs(r.t_start - revolution_end(st.next_rev - 1)) <= 0.5 * cfg.dt) st.revolutions.push_back(r);
  st.rev_start = t, st.rev_mass_out = 0.0, st.rev_holdup_start = r.holdup_end, st.rev_drive_start = drive;
  st.rev_torque_sum = st.rev_force_sum = st.rev_gap_sum = 0.0, st.rev_steps = 0;
  ++st.next_rev;
  if (until_stationary) judge_revolutions();
}

// until: stationary, at the end of a revolution: before the window, open it once the last `revolutions`
// are steady (from measure_after on), or when only that many remain before the limit; in the window, stop
// once it is steady and precise over at least `revolutions`.
void FeedSection::judge_revolutions() {
  const double t = sys.time();
  const auto n = static_cast<long long>(st.revolutions.size());
  const long long w = criteria.revolutions;
  if (!st.measuring) {
    if (st.open_due || !(t >= t_measure - 0.5 * cfg.dt)) return;
    const bool steady = n >= w && judge(st.revolutions, n - w, n, criteria, plate).steady;
    const bool late = t_end - t < static_cast<double>(w) * t_rev + 0.5 * cfg.dt;
    if (steady || late) st.open_due = true, st.opened_by = steady ? kOpenedSteady : kOpenedAtLimit;
    return;
  }
  if (n - st.window_rev < w) return;
  const StationarityVerdict v = judge(st.revolutions, st.window_rev, n, criteria, plate);
  st.reached = v.steady && v.precise;
}

// The granules in the machine: free spheres and rigid bodies [kg].
double FeedSection::holdup_mass() const {
  const auto& p = sys.particles();
  double m = 0.0;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.body[i] < 0) m += p.mass[i];
  for (int b = 0; b < sys.bodies().size(); ++b) m += sys.bodies().mass(b);
  return m;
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
  if (!progress) return;
  // with until: stationary, where the judgement stands: settling, or the window's whole revolutions so far
  const std::string where =
      !until_stationary ? std::string()
      : st.measuring
          ? fmt::format(", window {} rev", static_cast<long long>(st.revolutions.size()) - st.window_rev)
          : fmt::format(", settling (rev {})", st.revolutions.size());
  progress->update(sys.time() - st.t_origin,
                   fmt::format("{} granules, {} left, torque {:.3g} N m{}", granules_in(sys), st.left_total,
                               drive_torque(), where));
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
                       .plate_wall = plate_wall,
                       .criteria = criteria,
                       .until_stationary = until_stationary,
                       .limit_s = t_end,
                       .revolution_s = t_rev},
                      sys, st, loop_wall, heat.get(), out.directory());
}

}  // namespace gt::feed::detail
