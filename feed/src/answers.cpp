// SPDX-License-Identifier: MIT
// The feed-section run's answers over the measurement window and its outlet log (feed/answers.hpp).
#include "granutherm/feed/answers.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

#include "granutherm/blockflow/blockflow.hpp"
#include "granutherm/coupling/feed_heat.hpp"
#include "granutherm/coupling/feed_heat_answers.hpp"
#include "granutherm/coupling/pinch_report.hpp"
#include "granutherm/coupling/power_split.hpp"
#include "granutherm/io/atomic_file.hpp"

namespace gt::feed {

using namespace gt::coupling;  // the DEM <-> heat layer below: FeedHeat, dem_from_case, granule frames

namespace {

constexpr double kPi = std::numbers::pi;

io::Json stationarity_json(const Stationarity& x) {
  io::Json j = io::Json::object();
  j["first_half"] = x.first;
  j["second_half"] = x.second;
  j["difference_std_error"] = x.std_error;
  j["stationary"] = x.stationary;
  return j;
}

// power_by_partner_W: the dissipation of the window by contact partner [W].
io::Json partner_power(const dem::EnergyLedger& e, const dem::EnergyLedger& at_start, const ScrewWalls& sw,
                       const std::vector<int>& hopper_walls, int plate_wall, double window) {
  io::Json partner = io::Json::object();
  partner["barrel"] = class_power(e, at_start, 1 + sw.barrel, window);
  partner["screw_root"] = class_power(e, at_start, 1 + sw.screw_root, window);
  partner["screw_flight"] = class_power(e, at_start, 1 + sw.screw_flight, window);
  partner["granule"] = class_power(e, at_start, 0, window);
  partner["end_plate"] = class_power(e, at_start, 1 + sw.end_plate, window);
  double hopper_diss = 0.0;
  for (int w : hopper_walls) hopper_diss += class_power(e, at_start, 1 + w, 1.0);
  partner["hopper"] = hopper_diss / window;
  if (plate_wall >= 0) partner["outlet_plate"] = class_power(e, at_start, 1 + plate_wall, window);
  return partner;
}

// The throughput's and the torque's stationarity over the bins of the binned window: the mass bins from the
// outlet log (the granules that left while measuring), the torque bins as accumulated by the loop.
io::Json throughput_stationarity(const FeedAnswerSetup& setup, const FeedState& st, double window) {
  const size_t nbins = setup.bins;
  const double window_len = setup.binned_window;
  std::vector<double> bin_mass(nbins, 0.0);
  if (st.measuring)
    for (const Departure& d : st.departed)
      if (d.time_s >= st.t_start)
        bin_mass[std::min(nbins - 1, static_cast<size_t>((d.time_s - st.t_start) / window_len * nbins))] +=
            d.mass_kg;
  std::vector<double> r(nbins);
  for (size_t b = 0; b < nbins; ++b) r[b] = bin_mass[b] / (window / static_cast<double>(nbins)) * 3600.0;
  return stationarity_json(stationarity(r));
}
io::Json torque_stationarity(const FeedAnswerSetup& setup, const FeedState& st) {
  const size_t nbins = setup.bins;
  std::vector<double> r(nbins);
  for (size_t b = 0; b < nbins; ++b)
    r[b] = st.bin_steps[b] ? st.bin_torque[b] / static_cast<double>(st.bin_steps[b]) : 0.0;
  return stationarity_json(stationarity(r));
}

// The halves test over the window's revolutions (until: stationary, whose window is not known in advance).
io::Json revolution_halves(const FeedState& st, bool torque) {
  std::vector<double> r;
  for (size_t k = static_cast<size_t>(std::max<long long>(st.window_rev, 0)); k < st.revolutions.size(); ++k)
    r.push_back(torque ? st.revolutions[k].torque : st.revolutions[k].throughput() * 3600.0);
  return stationarity_json(stationarity(r));
}

// The residence times of the granules the hopper fed during the run, and the share of the window's outlet
// mass they are (the rest is the initial fill being pushed out).
io::Json residence_time(const FeedState& st) {
  std::vector<double> rt;
  double fed = 0.0, all = 0.0, fed_rt = 0.0;
  for (const Departure& d : st.departed) {
    if (!d.prefilled) rt.push_back(d.time_s - d.entered_s);
    if (!st.measuring || d.time_s < st.t_start) continue;
    all += d.mass_kg;
    if (!d.prefilled) fed += d.mass_kg, fed_rt += d.mass_kg * (d.time_s - d.entered_s);
  }
  io::Json r = io::Json::object();
  r["granules"] = static_cast<std::int64_t>(rt.size());
  r["note"] = "granules inserted by the hopper during the run (the initial fill is left out)";
  r["window_outlet_mass_share_hopper_fed"] = all > 0.0 ? fed / all : 0.0;
  if (fed > 0.0) r["window_hopper_fed_mass_mean_s"] = fed_rt / fed;
  if (!rt.empty()) {
    double mean = 0.0;
    for (double x : rt) mean += x / static_cast<double>(rt.size());
    r["mean_s"] = mean;
    r["p10_s"] = quantile(rt, 0.1);
    r["p50_s"] = quantile(rt, 0.5);
    r["p90_s"] = quantile(rt, 0.9);
  }
  return r;
}

// Each axial segment: its range, the dissipation by partner, the estimator, the barrel normal stress and the
// solid fraction (means over the samples).
io::Json segments_json(const FeedSegments& seg, const FeedState& st, double window, double ns, bool plate) {
  io::Json segs = io::Json::array();
  for (int k = 0; k < seg.count; ++k) {
    io::Json g = io::Json::object();
    g["z_begin_m"] = k * seg.length;
    g["z_end_m"] = std::min((k + 1) * seg.length, seg.z_out);
    io::Json d = io::Json::object();
    const char* names[kNumCls] = {"granule",   "barrel", "screw_root",  "screw_flight",
                                  "end_plate", "hopper", "outlet_plate"};
    for (int j = 0; j < kNumCls; ++j)
      if (j != kPlate || plate) d[names[j]] = st.seg_diss[k][j] / window;
    g["power_by_partner_W"] = d;
    io::Json es = io::Json::object();
    es["barrel"] = st.seg_est[k][0] / ns;
    es["screw"] = st.seg_est[k][1] / ns;
    es["granule"] = st.seg_est[k][2] / ns;
    g["power_estimator_W"] = es;
    g["barrel_normal_stress_Pa"] = st.seg_stress[k] / ns;
    g["solid_fraction"] = st.seg_fill[k] / ns;
    segs.push_back(g);
  }
  return segs;
}

// The block-flow baseline at the run's back pressure (the `block_flow` section).
io::Json block_flow(const config::ResolvedCase& c, const FeedGeometry& g, double p_back) {
  namespace bf = blockflow;
  const bf::PlugModel m = read_plug_model(c, g);
  const double p_in = c.si("block_flow.intake_pressure");
  const bf::StallCheck chk = bf::stall_check(m, p_in, p_back, g.conveying_length_m);
  io::Json b = io::Json::object();
  b["can_build_pressure"] = chk.can_build;
  b["message"] = chk.message;
  if (chk.can_build) {
    const bf::PowerSplit pw = bf::power(m, p_in, p_back, g.conveying_length_m);
    b["throughput_kg_per_h"] = pw.mass_flow_kg_s * 3600.0;
    b["drive_power_W"] = pw.drive_w;
    b["barrel_W"] = pw.barrel_w;
    b["screw_W"] = pw.screw_w;
    b["pressure_W"] = pw.press_w;
    b["torque_Nm"] = pw.torque_nm;
    b["specific_drive_power_J_per_g"] = pw.specific_energy_j_kg * 1e-3;
  }
  return b;
}

}  // namespace

Stationarity stationarity(const std::vector<double>& bins) {
  Stationarity s;
  const size_t m = bins.size(), h = m / 2;
  if (m < 4) return s;
  for (size_t k = 0; k < m; ++k) s.mean += bins[k] / static_cast<double>(m);
  for (size_t k = 0; k < h; ++k) s.first += bins[k] / static_cast<double>(h);
  for (size_t k = m - h; k < m; ++k) s.second += bins[k] / static_cast<double>(h);
  double var = 0.0;  // scatter about each half's mean
  for (size_t k = 0; k < m; ++k) {
    const double ref = k < h ? s.first : (k >= m - h ? s.second : s.mean);
    var += (bins[k] - ref) * (bins[k] - ref);
  }
  var /= static_cast<double>(std::max<size_t>(m - 2, 1));
  s.std_error = std::sqrt(2.0 * var / static_cast<double>(h));  // of (second - first)
  // a trend within two standard errors of the difference is indistinguishable from noise
  s.stationary = std::abs(s.second - s.first) <= 2.0 * s.std_error;
  return s;
}

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const auto k = static_cast<size_t>(std::floor(pos));
  const double f = pos - static_cast<double>(k);
  return k + 1 < v.size() ? v[k] * (1 - f) + v[k + 1] * f : v[k];
}

io::Json feed_answers(const config::ResolvedCase& c, const FeedAnswerSetup& setup, const dem::System& sys,
                      const FeedState& st, double loop_wall_s, FeedHeat* heat,
                      const std::filesystem::path& out_dir) {
  const dem::EnergyLedger& e = sys.ledger();
  const double window = st.measuring ? sys.time() - st.t_start : 0.0;
  if (!(window > 0.0)) {  // a step budget that ends before the measurement window (bench b2)
    io::Json s = io::Json::object();
    s["simulated_time_s"] = sys.time();
    s["granules_count"] = static_cast<std::int64_t>(granules_in(sys));
    return s;
  }
  const dem::EnergyLedger& at_start = st.at_start;
  const ScrewWalls& sw = setup.walls;
  const dem::TimeStepInfo& ts = setup.time_step;
  const ScrewDerived& derived = setup.derived;
  const double omega = setup.screw.omega(), p_back = setup.back_pressure;

  // The window's energy ledger: the drive's work on the granules, the other walls' (at rest: ~0), the
  // outlet's (the zone's, or the plate's), the granules carried in and out, against the changes of the
  // granules' energy.
  auto dwall = [&](int w) { return e.wall_work.at(w) - at_start.wall_work.at(w); };
  WindowLedger ledger = ledger_change(e, at_start);
  const double drive = dwall(sw.screw_root) + dwall(sw.screw_flight);
  double other_walls = dwall(sw.barrel) + dwall(sw.end_plate);
  for (int w : setup.hopper_walls) other_walls += dwall(w);
  const bool plate = setup.plate_wall >= 0;
  const double outlet = plate ? -dwall(setup.plate_wall) : -(e.hook_work - at_start.hook_work);
  const double cin = e.carried_in - at_start.carried_in, cout = e.carried_out - at_start.carried_out;
  ledger.drive_work = drive, ledger.outlet_work = outlet, ledger.carried_in = cin, ledger.carried_out = cout;
  ledger.residual = drive + other_walls - outlet + cin - cout - ledger.kinetic_change -
                    ledger.potential_change - ledger.elastic_stored_change - ledger.dissipated;
  ledger.scale = std::abs(drive);
  const double throughput = st.mass_left_window / window;  // [kg/s]
  const double torque = st.torque_steps ? st.torque_sum / static_cast<double>(st.torque_steps) : 0.0;
  const double drive_power = drive / window;

  io::Json s = io::Json::object();
  s["screw_speed_rpm"] = std::abs(omega) * 60.0 / (2 * kPi);
  s["back_pressure_bar"] = p_back * 1e-5;
  s["screw_diameter_m"] = setup.geometry.screw.diameter_m;
  s["time_step_s"] = ts.chosen_s;
  s["rayleigh_time_step_s"] = ts.rayleigh_s;
  s["time_step_limited_by"] = ts.limited_by;
  s["pi_N"] = derived.pi_n;
  s["simulated_time_s"] = sys.time();
  io::Json granules = io::Json::object();
  granules["count"] = static_cast<std::int64_t>(granules_in(sys));
  granules["inserted"] = static_cast<std::int64_t>(st.inserted);
  granules["initial_fill"] = static_cast<std::int64_t>(st.fill_granules);
  granules["left"] = static_cast<std::int64_t>(st.left_total);
  granules["shape"] = std::string(setup.shape);
  if (setup.spheres_per_granule > 1)
    granules["spheres_per_granule"] = static_cast<std::int64_t>(setup.spheres_per_granule);
  s["granules"] = granules;
  s["throughput_kg_per_h"] = throughput * 3600.0;
  s["torque_Nm"] = torque;
  s["drive_power_W"] = drive_power;
  s["drive_power_from_torque_W"] = torque * std::abs(omega);
  // undefined without output: absent, never zero (docs/design.md#summary-keys), with the reason beside it
  if (throughput > 0.0)
    s["specific_drive_power_J_per_g"] = drive_power / throughput * 1e-3;
  else
    s["specific_drive_power_note"] = "nothing left the outlet in the window: no specific drive power";

  s["power_by_partner_W"] = partner_power(e, at_start, sw, setup.hopper_walls, setup.plate_wall, window);
  s["power_by_mechanism_W"] = mechanism_power(e, at_start, window);
  io::Json est = io::Json::object();
  const double ns = st.samples ? static_cast<double>(st.samples) : 1.0;
  double est_sum[3] = {0, 0, 0};
  for (int k = 0; k < setup.segments.count; ++k)
    for (int j = 0; j < 3; ++j) est_sum[j] += st.seg_est[k][j] / ns;
  est["barrel"] = est_sum[0];
  est["screw"] = est_sum[1];
  est["granule"] = est_sum[2];
  s["power_estimator_W"] = est;

  io::Json ledger_j = ledger_json(ledger);
  ledger_j["other_wall_work"] = other_walls;  // barrel, end plate, hopper are at rest: ~0
  s["energy_ledger_J"] = ledger_j;

  io::Json feed = io::Json::object();
  if (st.t_origin > 0.0) feed["warm_start_from_s"] = st.t_origin;  // the start state's simulated time
  feed["window_s"] = window;
  feed["measure_after_s"] = st.t_start;
  feed["samples"] = static_cast<std::int64_t>(st.samples);
  feed["throughput_stationarity_kg_per_h"] =
      setup.until_stationary ? revolution_halves(st, false) : throughput_stationarity(setup, st, window);
  feed["torque_stationarity_Nm"] =
      setup.until_stationary ? revolution_halves(st, true) : torque_stationarity(setup, st);
  const double steps = st.torque_steps ? static_cast<double>(st.torque_steps) : 1.0;
  feed["back_pressure_by"] = plate ? "plate" : "zone";
  if (plate) {  // the force of the granules on the plate, the pressure it means, the plate's opening
    const double f_mean = st.zone_force_sum / steps;
    feed["outlet_plate_force_set_N"] = setup.back_force;
    feed["outlet_plate_force_mean_N"] = f_mean;
    feed["outlet_plate_pressure_mean_bar"] = f_mean / derived.annulus_area_m2 * 1e-5;
    feed["outlet_plate_area_m2"] = derived.annulus_area_m2;
    feed["outlet_plate_opening_mean_mm"] = st.plate_gap_sum / steps * 1e3;
    feed["outlet_plate_opening_max_mm"] = st.plate_gap_max * 1e3;
    feed["outlet_plate_closed_fraction"] = static_cast<double>(st.plate_closed_steps) / steps;
  } else {
    feed["outlet_zone_force_set_N"] = setup.back_force;
    feed["outlet_zone_force_mean_N"] = st.zone_force_sum / steps;
  }
  feed["annulus_area_m2"] = derived.channel_area_m2;  // the channel's cross-section (flight subtracted)
  // rolling indicator: the granules' (pellets': the bodies') mean |omega| in the bore, over the samples
  feed["granule_angular_speed_mean_rad_s"] = st.spin_sum / ns;
  feed["helix_angle_barrel_deg"] = derived.helix_angle_barrel_rad * 180.0 / kPi;
  feed["helix_angle_mean_deg"] = derived.helix_angle_mean_rad * 180.0 / kPi;
  feed["dem_particle_steps"] = st.particle_steps;
  feed["dem_particle_steps_per_s"] = loop_wall_s > 0.0 ? st.particle_steps / loop_wall_s : 0.0;
  feed["screw_missed_contacts"] = static_cast<std::int64_t>(sys.analytic_missed_contacts());
  // overlaps that did not stop the run but lie beyond the contact law's small-strain basis (whole run)
  feed["pinches"] = pinches_json(sys);
  feed["residence_time"] = residence_time(st);
  feed["segments"] = segments_json(setup.segments, st, window, ns, setup.plate_wall >= 0);
  s["feed_section"] = feed;

  add_stationarity(s, setup, st);
  if (c.has_section("block_flow")) s["block_flow"] = block_flow(c, setup.geometry, p_back);
  if (heat) {
    FeedRunFacts f{.window_s = window,
                   .mass_flow_kg_s = throughput,
                   .drive_power_W = drive_power,
                   .outlet_work_W = outlet / window,
                   .dem_dissipated_J = e.total_dissipated(),
                   .outlet = {}};
    for (const Departure& d : st.departed)
      if (d.time_s >= st.t_start) f.outlet.push_back({.mass = d.mass_kg, .T = d.T_K});
    add_heat_answers(s, c, *heat, f, out_dir);
  }
  return s;
}

void write_outlet_log(const std::filesystem::path& file, const std::vector<Departure>& departed,
                      bool with_heat) {
  std::string csv = "id,mass_kg,time_s,x_m,y_m,z_m,entered_s,residence_s";
  csv += with_heat ? ",T_degC\n" : "\n";
  for (const Departure& d : departed) {
    csv += fmt::format("{},{:.9g},{:.9g},{:.6g},{:.6g},{:.6g},{},{}", d.id, d.mass_kg, d.time_s, d.x, d.y,
                       d.z, d.prefilled ? std::string("") : fmt::format("{:.9g}", d.entered_s),
                       d.prefilled ? std::string("") : fmt::format("{:.9g}", d.time_s - d.entered_s));
    csv += with_heat ? fmt::format(",{:.6f}\n", d.T_K - 273.15) : "\n";
  }
  io::atomic_write_file(file, csv);
}

}  // namespace gt::feed
