// SPDX-License-Identifier: MIT
// Materials, per-pair contact properties, contact-law selection and the time-step rule.
//
// Time step (docs/physics/contact-laws.md#time-step, EDEM "Time Steps"): Rayleigh time of the smallest sphere
//   T_R = pi R sqrt(rho/G) / (0.1631 nu + 0.8766)                                   [s]
// and, for the piecewise-linear hysteretic law, the spring stability limit of its stiffest branch
//   dt_spring = 0.2 pi sqrt(m*/K2),  K2 = K1/e^2,  K1 = 5 R* min(Y1, Y2)               [s]
// (for Hertz-Mindlin the stiffness depends on the overlap; the Rayleigh rule is the EDEM/LIGGGHTS rule).
#pragma once

#include <string>
#include <vector>

namespace gt::dem {

/// Bulk properties of one material (granule polymer or wall steel).
struct Material {
  std::string name;
  double density = 1150.0;      ///< [kg/m^3]
  double shear_modulus = 6e8;   ///< G [Pa]
  double poisson_ratio = 0.43;  ///< nu [-]
  double yield_strength = 5e7;  ///< Y [Pa], used by the hysteretic (Walton-Braun) law
  double youngs_modulus() const { return 2.0 * shear_modulus * (1.0 + poisson_ratio); }  ///< E [Pa]
};

/// Properties of a material pair (granule-granule or granule-wall).
struct PairProperties {
  double restitution = 0.65;       ///< e [-]
  double friction = 0.5;           ///< mu (sliding) [-]
  double rolling_friction = 0.01;  ///< mu_r [-]
};

enum class NormalLaw { hertz_mindlin, hysteretic };
enum class TangentialStiffness { linear, mindlin };  ///< k_t = kappa K1, or 8 G* sqrt(R* delta)
enum class RollingModel { none, cdt, epsd };

struct ContactModel {
  NormalLaw normal = NormalLaw::hertz_mindlin;
  /// Hertz-Mindlin always uses Mindlin k_t (as LIGGGHTS); the hysteretic law uses this rule.
  TangentialStiffness tangential = TangentialStiffness::linear;
  double kappa = 2.0 / 7.0;  ///< k_t / K1 for the linear rule [-]
  RollingModel rolling = RollingModel::cdt;
  /// The hysteretic law's loading stiffness K1 = loading_factor R* min(Y1, Y2) [N/m]: 5 in EDEM's
  /// Hysteretic Spring; 6 pi for a fully plastic contact at Tabor's mean pressure 3Y
  /// (docs/physics/contact-laws.md#loading-stiffness).
  double loading_factor = kEdemLoadingFactor;
  static constexpr double kEdemLoadingFactor = 5.0;
  static constexpr double kTaborLoadingFactor = 6.0 * 3.14159265358979323846;
};

/// Material list plus a symmetric pair table over all materials.
class MaterialTable {
 public:
  int add(const Material& m);
  int size() const { return static_cast<int>(materials_.size()); }
  const Material& operator[](int i) const { return materials_.at(i); }
  void set_pair(int a, int b, const PairProperties& p);  ///< symmetric
  const PairProperties& pair(int a, int b) const;

 private:
  std::vector<Material> materials_;
  std::vector<PairProperties> pairs_;  // size n*n, row-major
};

/// Derived time-step quantities (for `granutherm check`).
struct TimeStepInfo {
  double rayleigh_s = 0.0;         ///< T_R of the smallest sphere [s]
  double rayleigh_fraction = 0.2;  ///< fraction used [-]
  double spring_limit_s = 0.0;     ///< 0.2 pi sqrt(m*/K_max), 0 if not applicable [s]
  double chosen_s = 0.0;           ///< min(fraction T_R, spring limit) [s]
  std::string limited_by;          ///< "rayleigh" or "spring"
};

/// Rayleigh time T_R = pi R sqrt(rho/G)/(0.1631 nu + 0.8766) [s].
double rayleigh_time(double radius, const Material& m);

/// Time step for spheres of radius >= min_radius made of `granule_mats`, touching each other and walls of
/// `wall_mats`, under `model`. Throws gt::ConfigError-free std::invalid_argument on bad input.
TimeStepInfo compute_time_step(const MaterialTable& mats, const std::vector<int>& granule_mats,
                               const std::vector<int>& wall_mats, double min_radius,
                               const ContactModel& model, double fraction = 0.2);

}  // namespace gt::dem
