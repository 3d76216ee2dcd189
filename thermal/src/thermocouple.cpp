// SPDX-License-Identifier: MIT
#include "granutherm/thermal/thermocouple.hpp"

#include "granutherm/common/checkpoint_io.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "granutherm/common/error.hpp"

namespace gt::thermal {

std::size_t Thermocouples::add(ThermocoupleSpec spec) {
  const auto& b = barrel_.spec();
  if (!(spec.depth >= 0.0 && spec.depth <= b.outer_radius - b.bore_radius))
    throw ConfigError("", 0, 0, "thermocouples." + spec.name + ".depth", std::to_string(spec.depth),
                      "the depth below the bore must lie inside the wall");
  if (!(spec.z >= 0.0 && spec.z <= b.length))
    throw ConfigError("", 0, 0, "thermocouples." + spec.name + ".z", std::to_string(spec.z),
                      "the axial position must lie on the barrel [0, length]");
  if (!(spec.tau >= 0.0))
    throw ConfigError("", 0, 0, "thermocouples." + spec.name + ".tau", std::to_string(spec.tau),
                      "must be >= 0 s");
  specs_.push_back(std::move(spec));
  const double T = field_temperature(specs_.size() - 1);
  reading_.push_back(T);
  last_field_.push_back(T);
  return specs_.size() - 1;
}

double Thermocouples::radius(std::size_t i) const {
  return barrel_.spec().bore_radius + specs_.at(i).depth;
}

double Thermocouples::field_temperature(std::size_t i) const {
  return barrel_.temperature_at(specs_.at(i).z, radius(i));
}

void Thermocouples::update(double dt) {
  for (std::size_t i = 0; i < specs_.size(); ++i) {
    const double T1 = field_temperature(i);
    const double tau = specs_[i].tau;
    if (tau <= 0.0 || dt <= 0.0) {
      reading_[i] = T1;
    } else {
      // T1 + (T_s0 - T0) e^{-x} - (T1 - T0)(1 - e^{-x})/x, x = dt/tau (stable for small x).
      const double T0 = last_field_[i];
      const double x = dt / tau;
      reading_[i] = T1 + (reading_[i] - T0) * std::exp(-x) + (T1 - T0) * std::expm1(-x) / x;
    }
    last_field_[i] = T1;
  }
}

double radial_heat_flow_per_length(double k, double r_in, double T_in, double r_out, double T_out) {
  return 2.0 * std::numbers::pi * k * (T_in - T_out) / std::log(r_out / r_in);
}

double integrate_axial(std::vector<std::pair<double, double>> s, double z0, double z1) {
  if (s.empty() || !(z1 > z0)) return 0.0;
  std::sort(s.begin(), s.end());
  auto q_at = [&](double z) {
    if (z <= s.front().first) return s.front().second;
    if (z >= s.back().first) return s.back().second;
    std::size_t i = 0;
    while (s[i + 1].first < z) ++i;
    const double w = (z - s[i].first) / (s[i + 1].first - s[i].first);
    return s[i].second + w * (s[i + 1].second - s[i].second);
  };
  // Exact for the piecewise-linear profile: trapezoids between z0, the sample positions, z1.
  std::vector<double> zs{z0};
  for (const auto& p : s)
    if (p.first > z0 && p.first < z1) zs.push_back(p.first);
  zs.push_back(z1);
  double sum = 0.0;
  for (std::size_t i = 0; i + 1 < zs.size(); ++i)
    sum += 0.5 * (q_at(zs[i]) + q_at(zs[i + 1])) * (zs[i + 1] - zs[i]);
  return sum;
}

double implied_barrel_heat_flow(const Thermocouples& tc, const std::vector<ThermocouplePair>& pairs,
                                double z0, double z1) {
  std::vector<std::pair<double, double>> samples;
  for (const auto& p : pairs) {
    const double Ti = tc.reading(p.inner), To = tc.reading(p.outer);
    const double k = tc.barrel().spec().steel.k(0.5 * (Ti + To));  // k at the pair's mean temperature
    samples.emplace_back(0.5 * (tc.spec(p.inner).z + tc.spec(p.outer).z),
                         radial_heat_flow_per_length(k, tc.radius(p.inner), Ti, tc.radius(p.outer), To));
  }
  return integrate_axial(std::move(samples), z0, z1);
}

void Thermocouples::save_checkpoint(ckpt::Writer& w) const {
  w.tag("TCPL");
  w.vec(reading_), w.vec(last_field_);
}

void Thermocouples::restore_checkpoint(ckpt::Reader& r) {
  r.tag("TCPL");
  std::vector<double> reading, field;
  r.vec(reading, "thermocouple readings", specs_.size());
  r.vec(field, "thermocouple fields", specs_.size());
  reading_ = std::move(reading), last_field_ = std::move(field);
}

}  // namespace gt::thermal
