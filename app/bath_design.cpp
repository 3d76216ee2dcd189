// SPDX-License-Identifier: MIT
// Sizing the water bath (app/bath_design.hpp). The granules' mean temperature follows from
// h_g(T̄_g) = h_g(T_mix) + (m_w Δh_w + C_v ΔT + Q_loss)/m_g (docs/physics/water-bath-and-balance.md#inverse);
// its sensitivity to the readings, dT̄_g/dT_mix ≈ 1 + (m_w c_w + C_v)/(m_g c_g), falls as the collected
// mass m_g = ṁ t_c grows against the water, so a longer collect time or less water resolves the mean
// better; the bath then rises more, and its heat loss (not modelled, to be kept small) grows.
#include "bath_design.hpp"

#include <cmath>

namespace gt::app {

BathDesignPoint bath_design_point(const BathDesignInputs& in, const thermal::EnthalpyCurve& granule,
                                  double water_mass, double collect_s) {
  const thermal::EnthalpyCurve water = coupling::water_enthalpy();
  coupling::WaterBath b = in.bath;
  b.water_mass = water_mass;
  const double m_g = in.mass_flow * collect_s;
  const auto fwd = coupling::mix_temperature(m_g, in.granule_T, granule, b, water);
  coupling::BathUncertainties u = in.u;
  const auto inv = coupling::mean_granule_temperature(m_g, fwd.T_mix, granule, b, water, u);
  return {.water_mass = water_mass,
          .collect_s = collect_s,
          .rise_K = fwd.T_mix - b.T_water0,
          .uncertainty_K = inv.uncertainty};
}

BathDesignPoint shortest_collect(const BathDesignInputs& in, const thermal::EnthalpyCurve& granule,
                                 double water_mass) {
  double lo = 1.0, hi = 3600.0;
  if (bath_design_point(in, granule, water_mass, hi).uncertainty_K > in.target)
    return {.water_mass = water_mass, .collect_s = 0.0, .rise_K = 0.0, .uncertainty_K = 0.0};
  if (bath_design_point(in, granule, water_mass, lo).uncertainty_K <= in.target)
    return bath_design_point(in, granule, water_mass, lo);
  while (hi - lo > 0.1) {  // the uncertainty falls monotonically with the collected mass
    const double mid = 0.5 * (lo + hi);
    (bath_design_point(in, granule, water_mass, mid).uncertainty_K > in.target ? lo : hi) = mid;
  }
  return bath_design_point(in, granule, water_mass, hi);
}

}  // namespace gt::app
