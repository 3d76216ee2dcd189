// SPDX-License-Identifier: MIT
#include "granutherm/coupling/heat_bridge.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "granutherm/common/error.hpp"
#include "granutherm/thermal/integrator.hpp"

namespace gt::coupling {

io::Json thermocouples_json(const thermal::Thermocouples& tc, const std::vector<double>& T) {
  io::Json a = io::Json::array();
  for (size_t i = 0; i < tc.size(); ++i) {
    io::Json t = io::Json::object();
    t["name"] = tc.spec(i).name;
    t["z_m"] = tc.spec(i).z;
    t["depth_m"] = tc.spec(i).depth;
    t["T_degC"] = T.at(i) - 273.15;
    a.push_back(t);
  }
  return a;
}

std::string barrel_field_csv(const thermal::Barrel& b) {
  std::string csv = "z_m,r_m,T_degC\n";
  for (int iz = 0; iz < b.nz(); ++iz)
    for (int ir = 0; ir < b.nr(); ++ir)
      csv += fmt::format("{:.6g},{:.6g},{:.6f}\n", b.node_z(iz), b.node_radius(ir),
                         b.temperature_at(b.node_z(iz), b.node_radius(ir)) - 273.15);
  return csv;
}

BridgeResult run_bridge(const config::ResolvedCase& c, FeedHeat& heat, double mdot) {
  const SliceStatistics& st = heat.statistics();
  const double w = st.window_s;
  if (!(w > 0.0))
    throw SimulationError("the bridge needs a DEM measurement window with heat (none was gathered)");
  if (!(mdot > 0.0))
    throw SimulationError("the bridge needs a throughput above zero: nothing left the outlet in the window");
  const thermal::Barrel& b0 = heat.barrel();
  thermal::ThermalNetwork& net0 = heat.network();
  const int nz = b0.nz(), nr = b0.nr();

  thermal::ThermalNetwork net;
  thermal::Barrel barrel(net, heat.barrel_spec());
  thermal::Screw screw(net, heat.screw_spec());
  // the state at the end of the DEM run
  for (int iz = 0; iz < nz; ++iz)
    for (int ir = 0; ir < nr; ++ir)
      net.set_temperature(barrel.cell(ir, iz), net0.temperature(b0.cell(ir, iz)));
  // (the DEM run's screw nodes come in the same order)
  const int curve = net.add_material(heat.granule_material());
  const int g_account = net.add_source_account("granule_friction");
  const int s_account = net.add_source_account("screw_friction");
  const int s_group = net.add_flow_group("granules->screw");

  BridgeResult r;
  // stream cells: slices with hold-up; heat of slices without (past the outlet) goes to the nearest cell
  std::vector<int> cell_of_slice(static_cast<size_t>(nz), -1);
  std::vector<thermal::NodeId> cells;
  std::vector<int> slice_of_cell;
  for (int k = 0; k < nz; ++k) {
    const double M = st.granule_mass_s[static_cast<size_t>(k)] / w;
    if (!(M > 0.0)) continue;
    const double T0 = st.granule_mass_T_s[static_cast<size_t>(k)] / st.granule_mass_s[static_cast<size_t>(k)];
    cell_of_slice[static_cast<size_t>(k)] = static_cast<int>(cells.size());
    cells.push_back(net.add_node(M, curve, T0));
    slice_of_cell.push_back(k);
    r.slice_z.push_back(barrel.node_z(k));
    r.slice_mass_kg.push_back(M);
  }
  if (cells.empty()) throw SimulationError("the bridge found no granules in the channel during the window");
  auto nearest_cell = [&](int k) {
    int best = 0;
    for (size_t j = 0; j < slice_of_cell.size(); ++j)
      if (std::abs(slice_of_cell[j] - k) < std::abs(slice_of_cell[static_cast<size_t>(best)] - k))
        best = static_cast<int>(j);
    return best;
  };
  const int chain = net.add_flow_chain(cells, mdot, curve, heat.feed_temperature_K(), "granule_stream");
  for (int k = 0; k < nz; ++k) {
    const auto kk = static_cast<size_t>(k);
    const int j = cell_of_slice[kk] >= 0 ? cell_of_slice[kk] : nearest_cell(k);
    const thermal::NodeId cell = cells[static_cast<size_t>(j)];
    const double Sg = st.granule_heat_J[kk] / w, Sb = st.barrel_heat_J[kk] / w, Ss = st.screw_heat_J[kk] / w;
    if (Sg != 0.0) net.add_source(cell, Sg, g_account);
    if (Sb != 0.0) net.add_source(barrel.cell(0, k), Sb, barrel.friction_account());
    if (Ss != 0.0 && screw.node_at(barrel.node_z(k)) != thermal::kNoNode)
      net.add_source(screw.node_at(barrel.node_z(k)), Ss, s_account);
    r.granule_sources_W += Sg, r.barrel_sources_W += Sb, r.screw_sources_W += Ss;
    const double Gb = st.barrel_G_s[kk] / w, Gs = st.screw_G_s[kk] / w;
    if (Gb > 0.0) net.add_edge(cell, barrel.cell(0, k), Gb, barrel.bore_group());
    if (Gs > 0.0 && screw.node_at(barrel.node_z(k)) != thermal::kNoNode)
      net.add_edge(cell, screw.node_at(barrel.node_z(k)), Gs, s_group);
  }
  const double input = r.granule_sources_W + r.barrel_sources_W + r.screw_sources_W;

  thermal::Thermocouples tc(barrel);
  for (size_t i = 0; i < heat.thermocouples().size(); ++i) tc.add(heat.thermocouples().spec(i));

  thermal::ThermalIntegrator integ(net, 0.0);
  const double step = c.si("heat.bridge.step"), t_max = c.si("heat.bridge.max_time");
  const double tol = c.si("heat.bridge.steady_tolerance");
  std::string& csv = r.history_csv;
  csv = "time_s,stored_J,outlet_T_degC,bore_W,coolant_W";
  for (size_t i = 0; i < tc.size(); ++i) csv += "," + tc.spec(i).name + "_degC";
  csv += "\n";
  auto rate = [&](const thermal::EnergyAccount& a, const char* name) {
    const thermal::EnergyTerm* t = a.find(name);
    return t ? t->watts : 0.0;
  };
  auto row = [&](double t, const thermal::EnergyAccount& a) {
    csv += fmt::format("{:.6g},{:.9g},{:.6g},{:.6g},{:.6g}", t, net.stored_energy(),
                       net.chain_outlet_temperature(chain) - 273.15,
                       rate(a, "barrel_friction") + rate(a, "granules->barrel"), -rate(a, "coolant"));
    for (size_t i = 0; i < tc.size(); ++i) csv += fmt::format(",{:.6g}", tc.reading(i) - 273.15);
    csv += "\n";
  };
  row(0.0, integ.energy_account());
  double t = 0.0, E_prev = net.stored_energy();
  while (t < t_max - 1e-9) {
    const double dt = std::min(step, t_max - t);
    integ.advance(t + dt);
    tc.update(dt);
    barrel.update_conductivity();
    t += dt;
    const double E = net.stored_energy();
    r.storage_rate_rel = std::abs(E - E_prev) / dt / std::max(input, 1e-30);
    E_prev = E;
    row(t, integ.energy_account());
    if (r.storage_rate_rel < tol) {
      r.steady = true;
      break;
    }
  }
  r.time_s = t;
  // the flows at the end (rates of the integrated terms at the latest time)
  const thermal::EnergyAccount a = integ.energy_account();
  r.bore_W = rate(a, "barrel_friction") + rate(a, "granules->barrel");
  r.screw_W = rate(a, "screw_friction") + rate(a, "granules->screw");
  r.coolant_W = -rate(a, "coolant");
  r.ambient_W = -rate(a, "ambient");
  r.outlet_T_K = net.chain_outlet_temperature(chain);
  const auto& hc = net.curve(curve);
  r.stream_dh_W = mdot * (hc.h(r.outlet_T_K) - hc.h(heat.feed_temperature_K()));
  for (thermal::NodeId n : cells) r.slice_T_K.push_back(net.temperature(n));
  r.barrel_csv = barrel_field_csv(barrel);
  for (size_t i = 0; i < tc.size(); ++i) r.thermocouple_T_K.push_back(tc.reading(i));
  r.thermocouple_heat_flow_W =
      heat.pairs().empty() ? 0.0
                           : thermal::implied_barrel_heat_flow(tc, heat.pairs(), 0.0, barrel.spec().length);
  return r;
}

}  // namespace gt::coupling
