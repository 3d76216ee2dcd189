// SPDX-License-Identifier: MIT
#include "granutherm/coupling/feed_heat_answers.hpp"

#include <fmt/format.h>

#include <cmath>

#include "granutherm/coupling/heat_bridge.hpp"
#include "granutherm/io/atomic_file.hpp"

namespace gt::coupling {

namespace {

constexpr double kC = 273.15;

// The temperature of the parcels' mass-averaged enthalpy (what a water bath measures).
double enthalpy_mean_T(const std::vector<GranuleParcel>& g, const thermal::EnthalpyCurve& h) {
  double m = 0.0, H = 0.0;
  for (const auto& p : g) m += p.mass, H += p.mass * h.h(p.T);
  return h.T_of_h(H / m);
}

}  // namespace

void append_heat_columns(io::TimeseriesRecord& row, const FeedHeat& heat) {
  row.emplace_back("granule_T_mean_K", heat.mean_granule_temperature_K());
  row.emplace_back("barrel_T_mean_K", heat.barrel().mean_temperature());
  const auto& tc = heat.thermocouples();
  for (size_t i = 0; i < tc.size(); ++i)
    row.emplace_back("thermocouple_" + tc.spec(i).name + "_K", tc.reading(i));
}

void add_heat_answers(io::Json& s, const config::ResolvedCase& c, FeedHeat& heat, const FeedRunFacts& f,
                      const std::filesystem::path& out_dir) {
  const double mdot = f.mass_flow_kg_s;
  // the bridge needs a throughput: with none, the answers are the DEM window's (and the summary says why)
  const bool bridge_wanted = c.text("heat.mode") == "bridged";
  const bool bridged = bridge_wanted && mdot > 0.0;
  const thermal::EnthalpyCurve& hg = heat.granule_curve();
  const double T_feed = heat.feed_temperature_K();
  const FeedHeat::WindowFlows wf = heat.window_flows();
  const SliceStatistics& st = heat.statistics();

  // The DEM window (fully coupled): always reported, the answers' source in mode coupled.
  io::Json h = heat.summary();
  h["dem_dissipated_total_J"] = f.dem_dissipated_J;
  {  // the granules' c_p(T), so that `granutherm bath --run` redoes the bath with the run's own material
    io::Json cp = io::Json::object(), T = io::Json::array(), v = io::Json::array();
    for (double x : hg.cp_table().x()) T.push_back(x);
    for (double y : hg.cp_table().y()) v.push_back(y);
    cp["temperatures_K"] = T;
    cp["values_J_per_kg_K"] = v;
    h["granule_cp"] = cp;
  }
  io::Json win = io::Json::object();
  win["window_s"] = f.window_s;
  win["bore_heat_flow_W"] = wf.bore_W;
  win["screw_heat_flow_W"] = wf.screw_W;
  win["coolant_heat_flow_W"] = wf.coolant_W;
  win["ambient_heat_flow_W"] = wf.ambient_W;
  win["barrel_storage_W"] = wf.barrel_storage_W;
  win["granule_storage_W"] = wf.granule_storage_W;
  double T_out_window = 0.0;
  if (!f.outlet.empty()) {
    T_out_window = enthalpy_mean_T(f.outlet, hg);
    double m = 0.0, H = 0.0;
    for (const auto& p : f.outlet) m += p.mass, H += p.mass * (hg.h(p.T) - hg.h(T_feed));
    win["granule_outlet_T_mean_degC"] = T_out_window - kC;
    win["outlet_enthalpy_flow_W"] = H / f.window_s;  // sum m (h(T) - h(T_feed)) of the granules that left
  }
  {
    std::vector<double> now;
    for (size_t i = 0; i < heat.thermocouples().size(); ++i) now.push_back(heat.thermocouples().reading(i));
    if (!now.empty()) win["thermocouples_at_end"] = thermocouples_json(heat.thermocouples(), now);
  }
  h["dem_window"] = win;

  // Granule temperature along the channel (DEM window mean) and the slices' heat sources.
  std::string csv = "z_m,holdup_kg,T_dem_degC,T_wall_contacts_degC,granule_heat_W,barrel_heat_W";
  std::vector<double> slice_T_bridge(static_cast<size_t>(heat.barrel().nz()), std::nan(""));

  BridgeResult br;
  if (bridged) {
    br = run_bridge(c, heat, mdot);
    io::atomic_write_file(out_dir / "bridge_history.csv", br.history_csv);
    io::atomic_write_file(out_dir / "barrel_temperature.csv", br.barrel_csv);
    for (size_t j = 0; j < br.slice_z.size(); ++j)
      slice_T_bridge[static_cast<size_t>(heat.barrel().bin_at(br.slice_z[j]))] = br.slice_T_K[j];
    csv += ",T_bridged_degC";
  }
  csv += "\n";
  const double w = st.window_s > 0.0 ? st.window_s : 1.0;
  for (int k = 0; k < heat.barrel().nz(); ++k) {
    const auto kk = static_cast<size_t>(k);
    const double M = st.granule_mass_s.empty() ? 0.0 : st.granule_mass_s[kk];
    if (!(M > 0.0)) continue;
    const double Tw = st.barrel_G_s[kk] > 0.0 ? st.contact_T_barrel_Gs[kk] / st.barrel_G_s[kk] : std::nan("");
    csv += fmt::format("{:.6g},{:.6g},{:.6g},{:.6g},{:.6g},{:.6g}", heat.barrel().node_z(k), M / w,
                       st.granule_mass_T_s[kk] / M - kC, Tw - kC, st.granule_heat_J[kk] / w,
                       st.barrel_heat_J[kk] / w);
    if (bridged) csv += fmt::format(",{:.6g}", slice_T_bridge[kk] - kC);
    csv += "\n";
  }
  io::atomic_write_file(out_dir / "channel_temperature.csv", csv);

  // The answers.
  std::vector<double> tc_T;
  double bore_W, screw_W, T_out;
  double tc_flow = 0.0;
  if (bridged) {
    tc_T = br.thermocouple_T_K, bore_W = br.bore_W, screw_W = br.screw_W, T_out = br.outlet_T_K;
    tc_flow = br.thermocouple_heat_flow_W;
    io::Json b = io::Json::object();
    b["time_s"] = br.time_s;
    b["steady"] = br.steady;
    b["storage_rate_rel"] = br.storage_rate_rel;
    b["granule_sources_W"] = br.granule_sources_W;
    b["barrel_sources_W"] = br.barrel_sources_W;
    b["screw_sources_W"] = br.screw_sources_W;
    b["bore_heat_flow_W"] = br.bore_W;
    b["coolant_heat_flow_W"] = br.coolant_W;
    b["ambient_heat_flow_W"] = br.ambient_W;
    b["stream_enthalpy_flow_W"] = br.stream_dh_W;
    b["note"] =
        "one stream cell per barrel slice at the slice's mean granule temperature, fed at z = 0 with the "
        "DEM throughput; sources and conductances are the DEM window's means (docs/coupled-heat.md)";
    h["bridge"] = b;
  } else {
    if (bridge_wanted) {
      io::Json b = io::Json::object();
      b["note"] = "not run: nothing left the outlet in the measurement window (no throughput to bridge)";
      h["bridge"] = b;
    }
    io::atomic_write_file(out_dir / "barrel_temperature.csv", barrel_field_csv(heat.barrel()));
    const auto& tc = heat.thermocouples();
    for (size_t i = 0; i < tc.size(); ++i) tc_T.push_back(tc.reading(i));
    bore_W = wf.bore_W, screw_W = wf.screw_W, T_out = f.outlet.empty() ? T_feed : T_out_window;
    if (!heat.pairs().empty())
      tc_flow = thermal::implied_barrel_heat_flow(tc, heat.pairs(), 0.0, heat.barrel_spec().length);
  }
  s["granule_feed_T_degC"] = T_feed - kC;
  s["heat_mode"] = bridged ? "bridged" : "coupled";  // bridged asked, no throughput: coupled, with a note
  if (!tc_T.empty()) s["thermocouples"] = thermocouples_json(heat.thermocouples(), tc_T);
  s["barrel_heat_flow_W"] = bore_W;
  if (!heat.pairs().empty()) s["barrel_heat_flow_thermocouples_W"] = tc_flow;
  s["screw_heat_flow_W"] = screw_W;
  if (bridged || !f.outlet.empty())  // no granule left and nothing bridged: no outlet temperature
    s["granule_outlet_T_mean_degC"] = T_out - kC;

  if (mdot > 0.0) {
    // water bath: the granules of collect_time, at the outlet temperature (bridged: the stream's; coupled:
    // the window's outlet population, scaled to the collected mass)
    const double t_c = c.si("heat.water_bath.collect_time");
    const double T_w0 = c.si("heat.water_bath.water_temperature");
    WaterBath bath{.water_mass = water_mass_from_volume(c.si("heat.water_bath.water_volume"), T_w0),
                   .T_water0 = T_w0,
                   .vessel_heat_capacity = c.si("heat.water_bath.vessel_heat_capacity"),
                   .heat_loss = 0.0};
    const double m_g = mdot * t_c;
    std::vector<GranuleParcel> parcels;
    if (bridged || f.outlet.empty()) {
      parcels.push_back({.mass = m_g, .T = T_out});
    } else {
      double m = 0.0;
      for (const auto& p : f.outlet) m += p.mass;
      for (const auto& p : f.outlet) parcels.push_back({.mass = p.mass * m_g / m, .T = p.T});
    }
    const BathForwardResult bf = mix_temperature(parcels, hg, bath, water_enthalpy());
    io::Json wb = io::Json::object();
    wb["collect_s"] = t_c;
    wb["water_kg"] = bath.water_mass;
    wb["vessel_J_per_K"] = bath.vessel_heat_capacity;
    wb["T_water0_degC"] = T_w0 - kC;
    wb["granule_mass_kg"] = m_g;
    wb["T_mix_degC"] = bf.T_mix - kC;
    wb["heat_loss_J"] = 0.0;
    s["water_bath"] = wb;

    // enthalpy balance
    io::Json eb = io::Json::object();
    const double m_dot_dh = mdot * (hg.h(T_out) - hg.h(T_feed));
    const double Q_dot = -(bore_W + screw_W);
    const double residual = m_dot_dh + f.outlet_work_W - f.drive_power_W - Q_dot;
    eb["m_dot_dh"] = m_dot_dh;
    eb["pressure_work"] = f.outlet_work_W;
    eb["W_diss"] = f.drive_power_W;
    eb["Q_dot"] = Q_dot;
    eb["residual"] = residual;
    eb["residual_rel"] = f.drive_power_W != 0.0 ? residual / f.drive_power_W : 0.0;
    if (!bridged) {
      // the DEM window is not at the thermal steady state: the granules in the machine store heat
      eb["granule_storage"] = wf.granule_storage_W;
      eb["note"] =
          "mode coupled: the window's granules store heat (granule_storage); the balance holds at "
          "the thermal steady state (mode bridged)";
    }
    s["enthalpy_balance_W"] = eb;
  }
  s["heat"] = h;
}

}  // namespace gt::coupling
