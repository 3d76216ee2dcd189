// SPDX-License-Identifier: MIT
// Is a feed run at steady state, and how precise are its answers? Judged over whole screw revolutions
// (docs/feed-section.md#run-until-stationary). Each revolution k of the run is one record: the mass that
// left m_k, the hold-up H at its start and end, the mean drive torque, the drive's work, the outlet's mean
// force (and the plate's opening). Over a window of n revolutions:
//   mass balance:  |H_end - H_start| <= holdup_change * sum m_k          (mass in balances mass out)
//                  |H_end - H_start| / n <= holdup_change_per_revolution * mean H
//   trend:         the least-squares slope b of x_k over k is zero within its 95 % interval,
//                  |b| <= t_{0.975, n-2} se(b), for throughput, torque, drive power, outlet force (and the
//                  plate's opening)
//   precision:     the standard error of the window mean, from the revolutions as batch means,
//                  se = s / sqrt(n) sqrt(f), is at most throughput_std_error and drive_power_std_error of
//                  the mean. f, the long-run over the independent variance, is the Newey-West estimate
//                  1 + 2 sum_(k<=M) (1 - k/(M+1)) r_k (Bartlett weights, M = floor(4 (n/100)^(2/9)); Newey &
//                  West 1994), at least (1 + r1)/(1 - r1) when r1 > 0 (AR(1), correlated batches; Law &
//                  Kelton, Simulation Modeling and Analysis) and at least 1/4.
// The specific drive power's standard error is the ratio estimator's, se(P/m) = sqrt(var(P_k - R m_k) / n) /
// mean m (delta method, with the covariance of P and m).
#pragma once

#include <limits>
#include <string>
#include <vector>

namespace gt::feed {

/// One screw revolution of a feed run.
struct Revolution {
  double t_start = 0.0, t_end = 0.0;  ///< [s]
  double mass_out = 0.0;              ///< granule mass that left the outlet during it [kg]
  double holdup_start = 0.0;          ///< granule mass in the machine at its start [kg]
  double holdup_end = 0.0;            ///< and at its end [kg]
  double torque = 0.0;                ///< mean drive torque [N m]
  double drive_work = 0.0;            ///< the drive's work on the granules [J]
  double outlet_force = 0.0;          ///< mean force on the plate, or applied by the zone [N]
  double plate_opening = 0.0;         ///< the plate's mean opening [m] (0 with the zone)
  double duration() const { return t_end - t_start; }
  double throughput() const { return mass_out / duration(); }     ///< [kg/s]
  double drive_power() const { return drive_work / duration(); }  ///< [W]
};

/// The criteria (feed_run.stationarity keys; their defaults in config/src/feed_schema.cpp).
struct StationarityCriteria {
  int revolutions = 4;                         ///< the moving window, and the least measurement window
  double holdup_change = 0.05;                 ///< of the mass that left in the window
  double holdup_change_per_revolution = 0.01;  ///< of the mean hold-up
  double throughput_std_error = 0.03;          ///< of the mean
  double drive_power_std_error = 0.03;         ///< of the mean
};

/// One criterion's value against its limit.
struct Criterion {
  std::string name;  ///< e.g. "holdup_change", "trend_torque", "std_error_throughput"
  double value = 0.0, limit = 0.0;
  bool pass = false;
  std::string meaning;  ///< what value and limit are, in words
};

/// Mean and standard error of a window mean (batch means over revolutions).
struct WindowMean {
  double mean = 0.0, std_error = std::numeric_limits<double>::infinity();  ///< inf: too few revolutions
  double relative() const { return mean != 0.0 ? std_error / mean : 0.0; }
};

/// A window's verdict: every criterion, and the window means with their standard errors.
struct StationarityVerdict {
  int revolutions = 0;
  double t_start = 0.0, t_end = 0.0;
  std::vector<Criterion> criteria;
  bool steady = false;   ///< mass balance and every trend test pass
  bool precise = false;  ///< the standard errors are within their targets
  WindowMean throughput, torque, drive_power, outlet_force, plate_opening;
  WindowMean specific_drive_power;  ///< [J/kg]; 0 when nothing left
};

/// Student's t quantile t_{0.975, dof} (two-sided 95 %), dof >= 1.
double student_t95(int dof);

/// Mean and batch-means standard error of x (lag-1 autocorrelation corrected when positive).
WindowMean batch_mean(const std::vector<double>& x);

/// Least-squares slope of x over its index and the slope's standard error (n >= 3; else {0, inf}).
struct Slope {
  double slope = 0.0, std_error = 0.0;
};
Slope trend(const std::vector<double>& x);

/// The verdict over revolutions [first, last) of `revs`; `plate`: judge the plate's opening too.
StationarityVerdict judge(const std::vector<Revolution>& revs, size_t first, size_t last,
                          const StationarityCriteria& c, bool plate);

}  // namespace gt::feed
