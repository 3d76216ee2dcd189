// SPDX-License-Identifier: MIT
// The bridge from a DEM measurement window (seconds) to the thermal steady state of the test stand
// (minutes; docs/coupled-heat.md). The DEM mechanics do not depend on temperature (no T-dependent friction
// or yield strength is modelled), so one stationary DEM window gives the heat sources for every later time;
// what takes minutes is the barrel's and the granule stream's heat-up. The bridge model, per barrel slice k
// (the barrel's axial cells):
//   granule stream: one cell of mass M_k (the window's mean hold-up), advected at the throughput m_dot
//     from the feed temperature at z = 0 (ThermalNetwork flow chain, upwind):
//       M_k dh_k/dt = m_dot (h_{k-1} - h_k) + S_g,k + G_b,k (T_bore,k - T_k) + G_s,k (T_screw,k - T_k)
//   S_g,k: friction heat that stays in the granules (window mean); G_b,k, G_s,k: the window's
//   time-averaged sums of the granule-bore and granule-screw contact conductances;
//   the barrel (same finite-volume model, cooling and surfaces) gets its friction share S_b,k in the bore
//   cell and the conduction from the stream; the screw likewise (adiabatic by default: nothing).
// It starts from the state at the end of the DEM run and advances in steps until the stored energy changes
// by less than steady_tolerance x the heat input per unit time. Limits (stated in the output): one stream
// cell per slice sees the slice's mean granule temperature, while the granules touching the bore are the
// ones the barrel friction heats (the window's conductance-weighted contact temperature is reported beside
// it); the feed enters at z = 0 at the full throughput, not spread over the hopper opening.
#pragma once

#include <string>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/coupling/feed_heat.hpp"
#include "granutherm/io/json.hpp"

namespace gt::coupling {

struct BridgeResult {
  double time_s = 0.0;                                    ///< physical time advanced
  bool steady = false;                                    ///< the tolerance was met before max_time
  double storage_rate_rel = 0.0;                          ///< |dE/dt| / heat input at the end
  double outlet_T_K = 0.0;                                ///< granule stream leaving the last cell
  std::vector<double> slice_z, slice_T_K, slice_mass_kg;  ///< the stream, per slice with hold-up
  std::vector<double> thermocouple_T_K;
  double bore_W = 0.0;       ///< into the barrel through the bore (friction share + conduction)
  double screw_W = 0.0;      ///< into the screw
  double coolant_W = 0.0;    ///< barrel -> coolant
  double ambient_W = 0.0;    ///< barrel -> room
  double stream_dh_W = 0.0;  ///< m_dot (h_out - h_feed)
  double granule_sources_W = 0.0, barrel_sources_W = 0.0, screw_sources_W = 0.0;
  double thermocouple_heat_flow_W = 0.0;  ///< implied by the pairs (cylindrical Fourier law), + = outwards
  std::string history_csv;                ///< time_s, stored energy, outlet T, flows, thermocouples
  std::string barrel_csv;                 ///< the barrel field at the end (barrel_field_csv)
};

/// Runs the bridge for the window gathered in `heat`, at throughput m_dot [kg/s].
BridgeResult run_bridge(const config::ResolvedCase& c, FeedHeat& heat, double mass_flow_kg_s);

/// The barrel's cell temperatures, one row per cell: z_m, r_m, T_degC (the thermal model's field).
std::string barrel_field_csv(const thermal::Barrel& barrel);

/// Thermocouple readings and the heat flow their pairs imply, for the summary.
io::Json thermocouples_json(const thermal::Thermocouples& tc, const std::vector<double>& readings_K);

}  // namespace gt::coupling
