// SPDX-License-Identifier: MIT
// Can the machine be fed at all? The largest granule the size distribution makes must fit the channel's
// cross-section, pass the hopper window and leave through the outlet plate's gap; an analytic screw the
// geometry refuses is refused here too, before `check` says "valid". What is legal but of little use (a
// granule deeper than the channel, a window of few granule diameters, a few granules per turn) is a warning
// for `check` to print. The flight clearance needs no rule here: no granule is meant to pass it (the
// clearance rule of check_feed keeps granules out of it).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/config/feed_fit.hpp"
#include "granutherm/dem/clump.hpp"

namespace gt::config {

namespace {

constexpr double kMm = 1e3;
// Below about 3 granule diameters an orifice jams by arching (Zuriguel et al., PRE 71, 051303, 2005; To
// et al., PRL 86, 71, 2001): the window starves the channel.
constexpr double kArchingDiameters = 3.0;
// Fewer granules per turn make a chain, not a bed: drive power and throughput move with each granule.
constexpr double kFewPerTurn = 10.0;
constexpr double kSolidFraction = 0.55;  // as check's granule estimate

// The two sorted extents of an object fit the two sorted sides of an opening.
bool passes(const std::array<double, 3>& e, double side_a, double side_b) {
  return e[0] <= std::min(side_a, side_b) && e[1] <= std::max(side_a, side_b);
}

std::string mm(double v) {
  return fmt::format("{:.4g} mm", v * kMm);
}

// The granule's spheres at the mean diameter, as gt::coupling::read_granule_template builds them (clumps in
// the frame the user wrote them: their bounding box is then an upper bound of the principal one).
struct GranuleSpheres {
  std::vector<dem::Vec3> offset;
  std::vector<double> radius;
  double volume = 0.0;
  /// Sorted bounding-box extents of the granule scaled by `scale`.
  std::array<double, 3> extents(double scale) const;
};

GranuleSpheres granule_spheres(const ResolvedCase& c) {
  const std::string& shape = c.text("granules.shape");
  const double d = c.si("granules.diameter");
  const int n = c.has("granules.sphere_count") ? static_cast<int>(c.integer("granules.sphere_count")) : 0;
  dem::ClumpTemplate t;
  if (shape == "sphere") {
    t = dem::sphere_template(d);
  } else if (shape == "cylinder") {
    t = dem::cylinder_template(d, c.si("granules.length_ratio") * d, n,
                               c.si("numerics.multisphere.volume_tolerance"));
  } else if (shape == "elliptical_cylinder") {
    t = dem::elliptical_cylinder_template(d, c.si("granules.aspect_ratio"), c.si("granules.length_ratio") * d,
                                          n, c.si("numerics.multisphere.envelope_tolerance"));
  } else {  // clump: [x, y, z, r, ...] in units of the diameter
    GranuleSpheres s;
    const auto& v = c.list("granules.clump_spheres");
    for (size_t k = 0; k + 3 < v.size(); k += 4) {
      s.offset.push_back({v[k] * d, v[k + 1] * d, v[k + 2] * d});
      s.radius.push_back(v[k + 3] * d);
      s.volume += 4.0 / 3.0 * std::numbers::pi * std::pow(v[k + 3] * d, 3);
    }
    return s;
  }
  return GranuleSpheres{t.offset, t.radius, t.volume};
}

std::array<double, 3> GranuleSpheres::extents(double scale) const {
  std::array<double, 3> lo{1e300, 1e300, 1e300}, hi{-1e300, -1e300, -1e300};
  for (size_t k = 0; k < radius.size(); ++k) {
    const std::array<double, 3> o{offset[k].x, offset[k].y, offset[k].z};
    for (size_t a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], o[a] - radius[k]);
      hi[a] = std::max(hi[a], o[a] + radius[k]);
    }
  }
  std::array<double, 3> e{};
  for (size_t a = 0; a < 3; ++a) e[a] = scale * std::max(0.0, hi[a] - lo[a]);
  std::sort(e.begin(), e.end());
  return e;
}

}  // namespace

double smallest_sphere_fraction(const ResolvedCase& c) {
  const GranuleSpheres s = granule_spheres(c);
  if (s.radius.empty()) return 1.0;
  return *std::min_element(s.radius.begin(), s.radius.end()) / (0.5 * c.si("granules.diameter"));
}

feed::ScrewParams read_screw_params(const ResolvedCase& c) {
  feed::ScrewParams s;
  s.diameter_m = c.si("screw.diameter");
  s.channel_depth_m = c.si("screw.channel_depth");
  s.lead_m = c.si("screw.lead");
  s.flight_width_m = c.si("screw.flight_width");
  s.clearance_m = c.si("screw.flight_clearance");
  s.tip_edge_radius_m = c.si("screw.flight_edge_radius");
  s.root_fillet_radius_m = c.si("screw.root_fillet_radius");
  s.z_start_m = 0.0;
  s.z_end_m = c.si("barrel.hopper_opening_length") + c.si("barrel.length_after_hopper");
  // the run's one conversion of screw.speed [rad/s]: the geometry's omega (signed to convey toward +z) and
  // the block-flow model's N are made from it
  s.speed_rev_s = c.si("screw.speed") / (2.0 * std::numbers::pi);
  return s;
}

FeedFit feed_fit(const ResolvedCase& c) {
  FeedFit f;
  const feed::ScrewParams s = read_screw_params(c);
  try {
    const std::string gm = "materials." + c.text("granules.material");
    f.derived = feed::derived_quantities(s, c.si(gm + ".density"), c.si(gm + ".shear_modulus"));
  } catch (const std::invalid_argument& e) {
    c.fail("screw", std::string(e.what()) + " (the analytic screw cannot be built)");
  }
  const double limit = c.si("granules.diameter_limit");
  const GranuleSpheres spheres = granule_spheres(c);
  f.largest = spheres.extents(1.0 + limit);
  f.granule_volume = spheres.volume;
  f.channel_depth = s.channel_depth_m + s.clearance_m;  // root to bore
  f.channel_width = f.derived.channel_width_barrel_m;   // the widest, at the bore
  f.window_length = c.si("barrel.hopper_opening_length");
  f.window_width =
      2.0 * (0.5 * s.diameter_m + s.clearance_m) * std::sin(0.5 * c.si("barrel.hopper_opening_angle"));
  return f;
}

namespace {

std::string largest_text(const ResolvedCase& c, const FeedFit& f) {
  const bool sphere = c.text("granules.shape") == "sphere";
  return fmt::format("granules.diameter {} (largest granule {} with granules.diameter_limit {:g} %{})",
                     mm(c.si("granules.diameter")), mm(sphere ? f.largest[2] : f.largest[0]),
                     100.0 * c.si("granules.diameter_limit"),
                     sphere ? ""
                            : fmt::format("; its extents {:.4g} x {:.4g} x {:.4g} mm", f.largest[0] * kMm,
                                          f.largest[1] * kMm, f.largest[2] * kMm));
}

}  // namespace

void check_feed_fit(const ResolvedCase& c) {
  const FeedFit f = feed_fit(c);
  if (!passes(f.largest, f.channel_depth, f.channel_width))
    c.fail(
        "granules.diameter",
        fmt::format("{} does not fit the channel: screw.channel_depth {} + screw.flight_clearance {} "
                    "from root to bore, {} wide between the flights (screw.lead {}, screw.flight_width "
                    "{}); allowed: granules whose two smallest extents fit the channel's depth and width",
                    largest_text(c, f), mm(c.si("screw.channel_depth")), mm(c.si("screw.flight_clearance")),
                    mm(f.channel_width), mm(c.si("screw.lead")), mm(c.si("screw.flight_width"))));
  if (!passes(f.largest, f.window_length, f.window_width))
    c.fail("granules.diameter",
           fmt::format("{} cannot enter the hopper window: barrel.hopper_opening_length {} by {} across "
                       "(barrel.hopper_opening_angle {}); allowed: granules whose two smallest extents fit "
                       "the window",
                       largest_text(c, f), mm(f.window_length), mm(f.window_width),
                       c.entry("barrel.hopper_opening_angle").text));
  if (c.text("outlet.back_pressure_by") == "plate" && c.has("outlet.plate.max_opening") &&
      !(c.si("outlet.plate.max_opening") > f.largest[0]))
    c.fail(
        "outlet.plate.max_opening",
        fmt::format("the plate never opens wide enough for the granules to leave: outlet.plate.max_opening "
                    "{} against the largest granule's smallest extent {} ({}); allowed: more than that",
                    mm(c.si("outlet.plate.max_opening")), mm(f.largest[0]), largest_text(c, f)));
}

std::vector<std::string> feed_fit_warnings(const ResolvedCase& c) {
  const FeedFit f = feed_fit(c);
  std::vector<std::string> w;
  const double h = c.si("screw.channel_depth");
  if (f.largest[0] > h)
    w.push_back(
        fmt::format("the largest granules ({}) are deeper than the channel (screw.channel_depth {}): "
                    "they stand above the flight tips, touch root and bore at once and jam in any "
                    "pinch; the block-flow baseline does not apply",
                    mm(f.largest[0]), mm(h)));
  // a granule partly in a groove stands into the bore, where the flight's tip passes at the clearance: rigid
  // granules wedge there (measured on the quickstart's machine with 4 grooves 2 mm deep: pinches of 54 % at
  // the flight, a third of its dissipation, the ledger off by 3e-3; 4.5 mm deep: clean)
  if (c.has_section("barrel.grooves") && c.si("barrel.grooves.depth") < f.largest[0])
    w.push_back(
        fmt::format("the grooves (barrel.grooves.depth {}) are shallower than the largest granule ({}): "
                    "a granule in a groove stands into the bore, the flight's tip wedges it at each "
                    "pass (pinches, and the energy ledger loses closure); make them deeper than a "
                    "granule, or read the pinch report",
                    mm(c.si("barrel.grooves.depth")), mm(f.largest[0])));
  const double window = std::min(f.window_length, f.window_width);
  if (window < kArchingDiameters * f.largest[1])
    w.push_back(
        fmt::format("the hopper window's narrower side ({}) is below {:g} widths of the largest granule ({} "
                    "each): granules "
                    "arch across it and the feed starves (barrel.hopper_opening_length, "
                    "barrel.hopper_opening_angle)",
                    mm(window), kArchingDiameters, mm(f.largest[1])));
  const double per_turn = kSolidFraction * f.derived.channel_volume_per_turn_m3 / f.granule_volume;
  if (per_turn < kFewPerTurn)
    w.push_back(
        fmt::format("about {:.0f} granules per screw turn (solid fraction {:g}): a chain, not a bed; "
                    "drive power and throughput move with every granule",
                    per_turn, kSolidFraction));
  return w;
}

}  // namespace gt::config
