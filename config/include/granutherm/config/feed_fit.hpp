// SPDX-License-Identifier: MIT
// Whether the machine of a feed-section case can be fed (config/src/feed_fit.cpp): the largest granule
// against the channel's cross-section, the hopper window and the outlet plate's gap; the analytic screw
// built once to catch what its geometry refuses.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "granutherm/feed/screw_geometry.hpp"

namespace gt::config {

class ResolvedCase;

/// The screw as the case gives it (diameter ... speed; z from the closed end to the flight's end).
feed::ScrewParams read_screw_params(const ResolvedCase& c);

/// What the fit rules compare [m].
struct FeedFit {
  feed::ScrewDerived derived{};
  std::array<double, 3> largest{};  ///< sorted extents of the largest granule (mean x (1 + diameter_limit))
  double channel_depth = 0.0;       ///< root to bore: channel depth + flight clearance
  double channel_width = 0.0;       ///< between the flights, normal to them, at the bore (the widest)
  double window_length = 0.0;       ///< hopper window, axial
  double window_width = 0.0;        ///< hopper window, across: its chord 2 R_b sin(angle/2)
  double granule_volume = 0.0;      ///< of the mean granule (clumps: the sum of their spheres)
};
/// Computes the fit; a screw the analytic geometry refuses fails as a ConfigError on `screw`.
FeedFit feed_fit(const ResolvedCase& c);

/// The refusals (ConfigError through c.fail): a granule that does not fit the channel or the window, a plate
/// that never opens wide enough.
void check_feed_fit(const ResolvedCase& c);
/// Legal but of little use, for `check` to print: granules deeper than the channel, a window of few granule
/// widths, few granules per turn.
std::vector<std::string> feed_fit_warnings(const ResolvedCase& c);

/// The smallest sphere radius of the granule template over half its diameter (1 for spheres).
double smallest_sphere_fraction(const ResolvedCase& c);

}  // namespace gt::config
