// SPDX-License-Identifier: MIT
#include "granutherm/dem/material.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gt::dem {

int MaterialTable::add(const Material& m) {
  if (!(m.density > 0) || !(m.shear_modulus > 0) || !(m.poisson_ratio > -1 && m.poisson_ratio < 0.5) ||
      !(m.yield_strength > 0))
    throw std::invalid_argument("material '" + m.name +
                                "': density, shear modulus, yield strength must be > 0 and -1 < nu < 0.5");
  const int n = size();
  std::vector<PairProperties> grown(static_cast<size_t>((n + 1) * (n + 1)));
  for (int a = 0; a < n; ++a)
    for (int b = 0; b < n; ++b) grown[a * (n + 1) + b] = pairs_[a * n + b];
  pairs_ = std::move(grown);
  materials_.push_back(m);
  return n;
}

void MaterialTable::set_pair(int a, int b, const PairProperties& p) {
  const int n = size();
  if (a < 0 || b < 0 || a >= n || b >= n) throw std::out_of_range("material pair index");
  if (!(p.restitution > 0 && p.restitution <= 1) || p.friction < 0 || p.rolling_friction < 0)
    throw std::invalid_argument("pair properties: need 0 < e <= 1, mu >= 0, mu_r >= 0");
  pairs_[a * n + b] = p;
  pairs_[b * n + a] = p;
}

const PairProperties& MaterialTable::pair(int a, int b) const {
  return pairs_.at(a * size() + b);
}

double rayleigh_time(double radius, const Material& m) {
  return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus) /
         (0.1631 * m.poisson_ratio + 0.8766);
}

TimeStepInfo compute_time_step(const MaterialTable& mats, const std::vector<int>& granule_mats,
                               const std::vector<int>& wall_mats, double min_radius,
                               const ContactModel& model, double fraction) {
  if (!(min_radius > 0) || !(fraction > 0) || granule_mats.empty())
    throw std::invalid_argument("compute_time_step: need min_radius > 0, fraction > 0, a granule material");
  TimeStepInfo info;
  info.rayleigh_fraction = fraction;
  info.rayleigh_s = 1e300;
  for (int g : granule_mats) info.rayleigh_s = std::min(info.rayleigh_s, rayleigh_time(min_radius, mats[g]));
  info.chosen_s = fraction * info.rayleigh_s;
  info.limited_by = "rayleigh";
  if (model.normal == NormalLaw::hysteretic) {
    double limit = 1e300;
    for (int a : granule_mats) {
      const double m = mats[a].density * 4.0 / 3.0 * std::numbers::pi * std::pow(min_radius, 3);
      auto consider = [&](int b, bool wall) {
        const double rstar = wall ? min_radius : 0.5 * min_radius;
        const double mstar = wall ? m : 0.5 * m;
        const double e = mats.pair(a, b).restitution;
        const double k1 =
            model.loading_factor * rstar * std::min(mats[a].yield_strength, mats[b].yield_strength);
        double kmax = k1 / (e * e);
        if (model.tangential == TangentialStiffness::linear) kmax = std::max(kmax, model.kappa * k1);
        limit = std::min(limit, 0.2 * std::numbers::pi * std::sqrt(mstar / kmax));
      };
      for (int b : granule_mats) consider(b, false);
      for (int b : wall_mats) consider(b, true);
    }
    info.spring_limit_s = limit;
    if (limit < info.chosen_s) {
      info.chosen_s = limit;
      info.limited_by = "spring";
    }
  }
  return info;
}

}  // namespace gt::dem
