// SPDX-License-Identifier: MIT
// Explicit contact conduction, every DEM step, over the DEM's contact slots: the scheme of LIGGGHTS-PUBLIC
// 3.8 `fix heat/gran/conduction` (default `contact_area overlap`) with `fix wall/gran ... temperature T_w`,
// for like-for-like comparisons (the B1 heat variant, ../shared/bench/b1). After each dem::System::step():
//   touching pair i-j:   Q_ij = H_ij (T_j - T_i),   H_ij = 4 k_i k_j/(k_i + k_j) sqrt(A_ij)
//                        A_ij = -pi/4 (r - R_i - R_j)(r + R_i - R_j)(r - R_i + R_j)(r + R_i + R_j)/r^2
//                        (the area of the circle where the two spheres intersect, r = centre distance)
//   touching wall w held at T_w (> 0):   Q_iw = H_iw (T_w - T_i),   H_iw = 4 k_i k_w/(k_i + k_w) sqrt(A_iw)
//                        A_iw = pi (R_i^2 - (R_i - delta)^2)   (every wall shape, as LIGGGHTS' primitives)
//   walls without a temperature are adiabatic; then forward Euler   T_i += dt sum Q_i/(m_i c_p,i).
// All fluxes of a step use the temperatures before it, so sum m c_p T changes by exactly dt sum Q_wall
// (pair fluxes cancel), up to round-off. k, c_p per DEM material (walls: their material's k); no
// temperature dependence, no heat sources, no radiation or gas gap: conduction through the overlap only.
// LIGGGHTS' `area_correction yes` (overlaps of softened materials scaled back to the original stiffness,
// delta *= (E*_ij/E*_orig,ij)^(2/3) for Hertz) is available through youngs_modulus_original; B1 leaves it
// off (and with unscaled stiffness it would change nothing). LIGGGHTS' directional heat flux (an output
// of its fix) is not computed.
//
// Data-oriented: pass 1 computes each pair slot's flux into a slot array (branch-free; 0 for pairs apart),
// pass 2 gathers it per particle through the DEM's CSR index in a fixed order, adds the wall fluxes and
// updates T. No atomics, no allocation per step; the temperatures are bitwise identical for any thread
// count (the wall-heat total is summed per thread, in thread order). Temperatures are
// stored in the DEM's current particle order and follow it (by id) when the DEM rebuilds its lists.
// Free spheres only (a rigid multi-sphere body would need one temperature per body).
#pragma once

#include <vector>

#include "granutherm/dem/system.hpp"

namespace gt::coupling {

struct ContactConductionOptions {
  double initial_temperature_K = 300.0;
  std::vector<double> conductivity;        ///< k [W/(m K)] per DEM material (granules and walls)
  std::vector<double> heat_capacity;       ///< c_p [J/(kg K)] per DEM material (> 0 for granules)
  std::vector<double> wall_temperature_K;  ///< per wall index; <= 0 or missing: adiabatic
  /// Empty: LIGGGHTS' area_correction off. Else E_orig [Pa] per DEM material (area_correction yes).
  std::vector<double> youngs_modulus_original;
  int parallel_min = 128;  ///< below this many spheres the passes run serially (fork/join cost)
};

class ContactConduction {
 public:
  /// Every sphere of `sys` starts at the initial temperature. Throws std::invalid_argument on bad options
  /// or rigid bodies in `sys`.
  ContactConduction(const dem::System& sys, ContactConductionOptions options);

  /// One explicit conduction step over the contacts of the DEM step just taken (call after sys.step()).
  void step(const dem::System& sys);

  /// Temperatures [K] in the DEM's current particle order (after the last step() or sync()).
  const std::vector<double>& temperatures() const { return T_; }
  /// Sets sphere i (current index) to T [K]. Call sync() first if the DEM may have rebuilt since.
  void set_temperature(int i, double T) { T_.at(static_cast<size_t>(i)) = T; }
  /// Follows the DEM's particle order (by id) if it changed since the last call; step() calls it.
  void sync(const dem::System& sys);

  /// sum m c_p T over the spheres [J] (LIGGGHTS' f_heattransfer).
  double thermal_energy_J() const;
  /// Mean temperature weighted by m c_p [K].
  double mean_temperature_K() const;
  /// Heat conducted from the walls into the spheres since construction [J].
  double wall_heat_J() const { return wall_heat_; }
  long long steps() const { return steps_; }

 private:
  template <bool kAreaCorrection>
  void step_t(const dem::System& sys);

  ContactConductionOptions o_;
  int nm_ = 0;                  // DEM materials
  std::vector<double> kfac_;    // 4 k_i k_j/(k_i + k_j) per material pair [nm * nm]
  std::vector<double> dscale_;  // overlap scale per material pair (area correction; 1 when off)
  std::vector<double> wall_T_;  // per wall [K], <= 0 adiabatic
  std::vector<int> wall_mat_;   // per wall
  bool correct_ = false;
  std::vector<double> T_;                            // per sphere, current order [K]
  std::vector<double> dt_C_;                         // dt/(m c_p) per sphere, current order [K/J]
  std::vector<double> C_;                            // m c_p per sphere [J/K]
  std::vector<long long> ids_;                       // ids in the order of T_
  std::vector<double> q_;                            // pass 1: flux of each pair slot into pair_a [W]
  std::vector<double> acc_;                          // wall heat of a step per block of pass 2
  std::vector<std::pair<long long, double>> by_id_;  // remap buffer
  long long rebuilds_seen_ = -1;
  long long steps_ = 0;
  double wall_heat_ = 0.0;
};

}  // namespace gt::coupling
