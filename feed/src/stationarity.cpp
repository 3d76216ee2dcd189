// SPDX-License-Identifier: MIT
// Steady state and precision of a feed run over whole screw revolutions (feed/stationarity.hpp).
#include "granutherm/feed/stationarity.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <string>

namespace gt::feed {

double student_t95(int dof) {
  // t_{0.975, dof} for dof = 1..30 (Abramowitz & Stegun, table 26.10); beyond, the Cornish-Fisher series
  static constexpr std::array<double, 30> kT = {12.706, 4.303, 3.182, 2.776, 2.571, 2.447, 2.365, 2.306,
                                                2.262,  2.228, 2.201, 2.179, 2.160, 2.145, 2.131, 2.120,
                                                2.110,  2.101, 2.093, 2.086, 2.080, 2.074, 2.069, 2.064,
                                                2.060,  2.056, 2.052, 2.048, 2.045, 2.042};
  if (dof < 1) return std::numeric_limits<double>::infinity();
  if (dof <= 30) return kT[static_cast<size_t>(dof - 1)];
  const double z = 1.959963984540054, n = dof;
  return z + (z * z * z + z) / (4 * n) + (5 * std::pow(z, 5) + 16 * z * z * z + 3 * z) / (96 * n * n);
}

WindowMean batch_mean(const std::vector<double>& x) {
  WindowMean w;
  const size_t n = x.size();
  for (double v : x) w.mean += v / static_cast<double>(n);
  if (n < 2) return w;
  // 1. the autocorrelations r_k = sum d_t d_(t-k) / sum d_t^2 of the revolutions' deviations d
  std::vector<double> d(n);
  for (size_t k = 0; k < n; ++k) d[k] = x[k] - w.mean;
  double ss = 0.0;
  for (double v : d) ss += v * v;
  auto r = [&](size_t lag) {
    double c = 0.0;
    for (size_t k = lag; k < n; ++k) c += d[k] * d[k - lag];
    return ss > 0.0 ? c / ss : 0.0;
  };
  // 2. the long-run variance over the independent one: Newey-West (Bartlett weights, bandwidth
  // floor(4 (n/100)^(2/9)), Newey & West 1994), which a negative correlation (a revolution that let
  // more out is followed by one that lets less: the plate's bursts) shrinks ...
  const auto lags = std::min<size_t>(n - 1, static_cast<size_t>(4.0 * std::pow(n / 100.0, 2.0 / 9.0)));
  double hac = 1.0;
  for (size_t k = 1; k <= lags; ++k) hac += 2.0 * (1.0 - static_cast<double>(k) / (lags + 1.0)) * r(k);
  // 3. ... at least the AR(1) inflation (1 + r1)/(1 - r1) of a positive lag-1 correlation, capped so that a
  // short, strongly correlated window reads as imprecise rather than infinite; and never below 1/4: a
  // short window's negative correlation is itself uncertain, so it may at most halve the standard error
  const double r1 = r(1);
  const double ar1 = r1 > 0.0 ? (1.0 + r1) / std::max(1.0 - r1, 0.05) : 1.0;
  const double inflate = std::max({hac, r1 > 0.0 ? ar1 : 0.0, 0.25});
  w.std_error = std::sqrt(ss / static_cast<double>(n - 1) * inflate / static_cast<double>(n));
  return w;
}

Slope trend(const std::vector<double>& x) {
  const size_t n = x.size();
  if (n < 3) return {0.0, std::numeric_limits<double>::infinity()};
  const double kbar = 0.5 * static_cast<double>(n - 1);
  double xbar = 0.0;
  for (double v : x) xbar += v / static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double dk = static_cast<double>(k) - kbar;
    sxx += dk * dk, sxy += dk * (x[k] - xbar);
  }
  const double b = sxy / sxx;
  double res = 0.0;
  for (size_t k = 0; k < n; ++k) {
    const double e = x[k] - xbar - b * (static_cast<double>(k) - kbar);
    res += e * e;
  }
  return {b, std::sqrt(res / static_cast<double>(n - 2) / sxx)};
}

namespace {

// |slope| against t se(slope): value and limit as the change over the window, in the quantity's unit.
Criterion trend_criterion(const std::string& what, const std::vector<double>& x) {
  const Slope s = trend(x);
  const double span = static_cast<double>(x.size() - 1);
  const double t = student_t95(static_cast<int>(x.size()) - 2);
  Criterion c{.name = "trend_" + what,
              .value = std::abs(s.slope) * span,
              .limit = t * s.std_error * span,
              .pass = false,
              .meaning =
                  "|least-squares change of the revolution means over the window| against its 95 % "
                  "interval (" +
                  what + ", in the answer's unit)"};
  c.pass = c.value <= c.limit;
  if (x.size() < 3) c.value = c.limit = 0.0, c.pass = false;  // no trend test on fewer than 3 revolutions
  return c;
}

Criterion precision_criterion(const std::string& what, const WindowMean& m, double target) {
  Criterion c{
      .name = "std_error_" + what,
      .value = m.mean != 0.0 ? m.std_error / std::abs(m.mean) : std::numeric_limits<double>::infinity(),
      .limit = target,
      .pass = false,
      .meaning = "standard error of the window mean over the mean (" + what + ")"};
  c.pass = c.value <= c.limit;
  return c;
}

}  // namespace

StationarityVerdict judge(const std::vector<Revolution>& revs, size_t first, size_t last,
                          const StationarityCriteria& c, bool plate) {
  StationarityVerdict v;
  last = std::min(last, revs.size());
  if (first >= last) return v;
  const size_t n = last - first;
  v.revolutions = static_cast<int>(n);
  v.t_start = revs[first].t_start, v.t_end = revs[last - 1].t_end;
  std::vector<double> m, T, P, F, G, mass, work;
  double left = 0.0, holdup = 0.0;
  for (size_t k = first; k < last; ++k) {
    const Revolution& r = revs[k];
    m.push_back(r.throughput()), T.push_back(r.torque), P.push_back(r.drive_power());
    F.push_back(r.outlet_force), G.push_back(r.plate_opening);
    left += r.mass_out, holdup += 0.5 * (r.holdup_start + r.holdup_end) / static_cast<double>(n);
  }
  v.throughput = batch_mean(m), v.torque = batch_mean(T), v.drive_power = batch_mean(P);
  v.outlet_force = batch_mean(F), v.plate_opening = batch_mean(G);
  if (v.throughput.mean > 0.0) {  // the ratio estimator P/m and its delta-method standard error
    const double R = v.drive_power.mean / v.throughput.mean;
    std::vector<double> d(n);
    for (size_t k = 0; k < n; ++k) d[k] = P[k] - R * m[k];
    v.specific_drive_power = {R, batch_mean(d).std_error / v.throughput.mean};
  }
  // 1. mass balance
  const double dH = std::abs(revs[last - 1].holdup_end - revs[first].holdup_start);
  const double inf = std::numeric_limits<double>::infinity();
  v.criteria.push_back({.name = "holdup_change",
                        .value = left > 0.0 ? dH / left : inf,
                        .limit = c.holdup_change,
                        .pass = false,
                        .meaning = "|change of the hold-up over the window| / mass that left in it"});
  v.criteria.push_back({.name = "holdup_change_per_revolution",
                        .value = holdup > 0.0 ? dH / static_cast<double>(n) / holdup : inf,
                        .limit = c.holdup_change_per_revolution,
                        .pass = false,
                        .meaning = "|change of the hold-up| per revolution / mean hold-up"});
  // 2. trends
  v.criteria.push_back(trend_criterion("throughput_kg_per_s", m));
  v.criteria.push_back(trend_criterion("torque_Nm", T));
  v.criteria.push_back(trend_criterion("drive_power_W", P));
  v.criteria.push_back(trend_criterion("outlet_force_N", F));
  if (plate) v.criteria.push_back(trend_criterion("plate_opening_m", G));
  for (Criterion& k : v.criteria)
    if (k.name.rfind("holdup", 0) == 0) k.pass = k.value <= k.limit;
  v.steady = n >= 3;
  for (const Criterion& k : v.criteria) v.steady = v.steady && k.pass;
  // 3. precision
  const Criterion pm = precision_criterion("throughput", v.throughput, c.throughput_std_error);
  const Criterion pp = precision_criterion("drive_power", v.drive_power, c.drive_power_std_error);
  v.precise = pm.pass && pp.pass;
  v.criteria.push_back(pm), v.criteria.push_back(pp);
  return v;
}

}  // namespace gt::feed
