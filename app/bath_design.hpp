// SPDX-License-Identifier: MIT
// `granutherm bath --design`: which water mass and collect time resolve the granules' mean temperature to a
// target uncertainty, given the probe's (app/bath_design.cpp).
#pragma once

#include <vector>

#include "granutherm/coupling/water_bath.hpp"

namespace gt::app {

/// What the design is for: the granules' mass flow and expected temperature, the bath before the shot (its
/// water mass is the design's variable), the uncertainties of the readings and the other inputs.
struct BathDesignInputs {
  double mass_flow = 0.0;    ///< [kg/s]
  double granule_T = 0.0;    ///< expected mean granule temperature [K]
  coupling::WaterBath bath;  ///< T_water0, vessel, heat loss (water_mass is varied)
  coupling::BathUncertainties u;
  double target = 0.0;  ///< the target standard uncertainty of the mean granule temperature [K]
};

/// One design: a water mass and collect time, the bath's rise and the resulting uncertainty.
struct BathDesignPoint {
  double water_mass = 0.0, collect_s = 0.0, rise_K = 0.0, uncertainty_K = 0.0;
};

/// The uncertainty of the granules' mean temperature for `water_mass` and `collect_s`: the forward mix at
/// the expected temperature, then the inverse with the readings' uncertainties (first-order propagation).
BathDesignPoint bath_design_point(const BathDesignInputs& in, const thermal::EnthalpyCurve& granule,
                                  double water_mass, double collect_s);

/// The shortest collect time (within [1 s, 3600 s], to 0.1 s) at which `water_mass` meets the target, or a
/// point with collect_s = 0 when even 3600 s does not.
BathDesignPoint shortest_collect(const BathDesignInputs& in, const thermal::EnthalpyCurve& granule,
                                 double water_mass);

}  // namespace gt::app
