// SPDX-License-Identifier: MIT
// Feed-section keys (docs/physics/screw-geometry-and-block-flow.md, seed paper test stand). Geometry is
// analytic (feed/geometry, docs/screw-geometry.md); the block-flow baseline is feed/blockflow.
#include "granutherm/config/feed_schema.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>
#include <string>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/config/feed_fit.hpp"

namespace gt::config {

namespace u = gt::units;

std::shared_ptr<Schema> screw_section() {
  auto s = std::make_shared<Schema>(
      "Single-flight screw (analytic surfaces: root cylinder, helicoid flanks, rounded flight edges). It "
      "turns "
      "so that it conveys toward +z, away from the closed upstream end.");
  s->quantity("diameter", u::kLength, positive(), "mm", "flight-tip diameter D");
  s->quantity("channel_depth", u::kLength, positive(), "mm", "channel depth h (root diameter D - 2h)");
  s->quantity("lead", u::kLength, positive(), "mm", "lead (pitch) t; square pitch t = D");
  s->quantity("flight_width", u::kLength, positive(), "mm",
              "flight width e, normal to the flight at the tip");
  s->quantity("flight_clearance", u::kLength, positive(), "mm",
              "radial clearance between flight tip and bore; below the smallest granule radius (pellets: of "
              "their smallest sphere)");
  s->quantity("flight_edge_radius", u::kLength, non_negative(), "mm", "rounding of the flank-tip edges");
  s->quantity("root_fillet_radius", u::kLength, non_negative(), "mm", "fillet between flank and root");
  s->quantity("speed", u::kAngularVelocity, positive(), "rpm", "screw speed N");
  s->string("material",
            "screw material (under `materials`); its pair with the granules sets the screw friction");
  return s;
}

std::shared_ptr<Schema> barrel_section() {
  auto grooves = std::make_shared<Schema>(
      "Grooves in the bore over the feed length (grooved feed bush), rectangular profile.");
  grooves->choice("kind", {"axial", "helical"}, "axial or helical grooves");
  grooves->integer("count", closed(1, 64), "number of grooves");
  grooves->quantity("width", u::kLength, positive(), "mm", "circumferential width at the bore");
  grooves->quantity("depth", u::kLength, positive(), "mm", "radial depth");
  grooves->quantity("length", u::kLength, positive(), "mm", "grooved axial length from the upstream end");
  grooves->quantity("lead", u::kLength, positive(), "mm", "helical grooves: lead of the groove helix")
      .optional();

  auto s = std::make_shared<Schema>(
      "The barrel: bore, hopper opening at the top (upstream end), conveying length after it.");
  s->string("material",
            "barrel material (under `materials`); its pair with the granules sets the barrel friction");
  s->quantity("hopper_opening_length", u::kLength, positive(), "mm",
              "axial length of the opening (seed: 90 mm)");
  s->quantity("hopper_opening_angle", u::kAngle, open_closed(0.0, std::numbers::pi), "deg",
              "full opening angle of the window, centred at the top");
  s->quantity("length_after_hopper", u::kLength, positive(), "mm",
              "screw length after the opening (seed: 6 D)");
  s->quantity(
       "hopper_edge_radius", u::kLength, non_negative(), "mm",
       "fillet of the opening's edges with the bore; 0: sharp (the seed's EDEM geometry); at most half "
       "the opening's length, opening angle below 180 deg, smooth bore only (docs/screw-geometry.md)")
      .defaults_to("0 mm");
  s->section("grooves", grooves, "grooved bore (optional)").optional();
  s->string("end_plate_material",
            "material of the closed upstream end (under `materials`); absent: the barrel's, as `check` says")
      .optional();
  return s;
}

std::shared_ptr<Schema> hopper_section() {
  auto s = std::make_shared<Schema>(
      "The hopper above the opening: vertical walls on the window's edges, flood-fed by overlap-free "
      "insertion of granules at rest up to a fill level.");
  s->string("material", "hopper wall material (under `materials`)");
  s->quantity("height", u::kLength, positive(), "mm", "hopper wall height above the top of the bore");
  s->quantity("fill_level", u::kLength, positive(), "mm",
              "granules are inserted up to this height above the top of the bore (at most `height`)");
  return s;
}

std::shared_ptr<Schema> stationarity_section() {
  auto s = std::make_shared<Schema>(
      "When a feed run is at steady state and its answers precise, judged over whole screw revolutions "
      "(docs/feed-section.md#run-until-stationary): mass balance, no trend, standard errors within target");
  s->integer("revolutions", closed(3, 1000),
             "the moving window of whole revolutions that must be steady before the measurement window opens "
             "(until: stationary), and the least length of the measurement window")
      .defaults_to("4");
  s->number("holdup_change", open_closed(0.0, 1.0),
            "steady: the granule mass in the machine changes over the window by at most this share of the "
            "mass that left in it")
      .defaults_to("0.05");
  s->number("holdup_change_per_revolution", open_closed(0.0, 1.0),
            "steady: and by at most this share of the mean hold-up per revolution")
      .defaults_to("0.01");
  s->number("throughput_std_error", open_closed(0.0, 1.0),
            "precise: the standard error of the window's throughput, relative to it (revolutions as batch "
            "means)")
      .defaults_to("0.03");
  s->number("drive_power_std_error", open_closed(0.0, 1.0),
            "precise: the standard error of the window's drive power, relative to it")
      .defaults_to("0.03");
  return s;
}

std::shared_ptr<Schema> feed_run_section() {
  auto s = std::make_shared<Schema>(
      "Simulating the feed section (`granutherm run`): how long, how it starts, what is measured when.");
  s->choice("until", {"duration", "stationary"},
            "duration: run for `duration`, measure from `measure_after`; stationary: open the measurement "
            "window once the last `stationarity.revolutions` revolutions are steady (not before "
            "`measure_after`), stop once the window is steady and precise, `duration` being the limit")
      .defaults_to("duration");
  s->quantity("duration", u::kTime, positive(), "s",
              "simulated time (until: stationary, the limit: the run stops there, steady or not)");
  s->quantity("measure_after", u::kTime, non_negative(), "s",
              "start of the measurement window (discard the start-up before it); until: stationary, the "
              "earliest start, and the phase of the revolutions the run is judged by");
  s->section("stationarity", stationarity_section(), "steady state and precision").defaults_to("{}");
  s->choice(
      "initial_fill", {"empty", "channel", "compacted"},
      "empty: the hopper fills the channel; channel: the channel starts filled (random sequential "
      "addition, solid fraction about 0.3) to skip the filling transient; compacted: granules on a "
      "staggered lattice of layers between root and bore (on the 30 mm stand 1.8 times the loose fill's "
      "granules: a shorter transient)");
  return s;
}

std::shared_ptr<Schema> outlet_plate_section() {
  auto s = std::make_shared<Schema>(
      "The force-controlled annular pressure plate (option 1 of "
      "docs/physics/screw-geometry-and-block-flow.md#back-pressure-options, the test stand's spring-loaded "
      "cone): beyond the flight's end the bore goes on for `chamber_length` and ends in the barrel's flange; "
      "the plate, a plane across the bore, sits on that flange and is pushed upstream with p x pi (R_b^2 - "
      "R_s^2); the granules push it open and leave through the gap between plate and flange "
      "(docs/feed-section.md)");
  s->quantity("chamber_length", u::kLength, positive(), "mm",
              "axial length of the bore between the flight's end and the flange (the plate's seat): the "
              "flight-free chamber where the conveyed granules compact against the plate");
  s->quantity("max_opening", u::kLength, positive(), "mm",
              "the plate's travel limit beyond its seat (the cone's stroke): the gap never opens wider");
  s->quantity("max_speed", u::kVelocity, positive(), "m/s",
              "the plate moves at v = max_speed (F_set - F)/F_set, at most this fast: a massless plate with "
              "viscous damping F_set/max_speed (the quasi-static limit of the cone on its spring); fast "
              "against the opening the throughput needs: at 0.05 m/s the quickstart's plate opened too "
              "slowly and the conveyed granules crushed in the closed chamber")
      .defaults_to("0.5 m/s");
  s->string("material", "plate material (under `materials`); absent: the barrel's, as `check` says")
      .optional();
  return s;
}

std::shared_ptr<Schema> outlet_section() {
  auto s = std::make_shared<Schema>("The outlet.");
  s->quantity("back_pressure", u::kPressure, positive(), "bar", "pressure at the outlet (seed: 36-164 bar)");
  s->choice("back_pressure_by", {"zone", "plate"},
            "zone: the seed's EDEM force field, an axial body force on the granules of the last "
            "`zone_length` of the screw (option 2 of "
            "docs/physics/screw-geometry-and-block-flow.md#back-pressure-options); plate: a force-controlled "
            "annular plate "
            "beyond the flight's end that the granules push open (option 1, the test stand's cone; the "
            "`plate` section)")
      .defaults_to("zone");
  s->section("plate", outlet_plate_section(), "the pressure plate (back_pressure_by: plate)").optional();
  s->quantity(
       "zone_length", u::kLength, positive(), "mm",
       "length of the back-pressure zone, the last part of the screw: the granules in it share the axial "
       "force p x channel cross-section by mass (the seed's EDEM force field); they leave at the "
       "flight's end")
      .optional();
  s->choice("zone_force", {"limited", "full"},
            "limited: the zone's force grows with its fill up to p x A and spares granules moving upstream "
            "(numerics.feed.zone_full_solid_fraction, zone_release_speed; docs/feed-section.md); full: the "
            "granules in the zone always share exactly p x A (the seed's force field taken literally: a few "
            "loose granules carry the whole force and are thrown back)")
      .defaults_to("limited");
  return s;
}

std::shared_ptr<Schema> block_flow_section() {
  auto s = std::make_shared<Schema>(
      "Assumptions of the block-flow baseline (Darnell-Mol plug, "
      "docs/physics/screw-geometry-and-block-flow.md#block-flow) printed by `check` beside "
      "the DEM.");
  s->quantity("bulk_density", u::kDensity, positive(), "kg/m^3", "bulk density of the compacted plug");
  s->number("stress_ratio", open_closed(0.0, 1.0), "lateral/axial stress ratio K (1: isotropic)");
  s->quantity("intake_pressure", u::kPressure, positive(), "bar",
              "plug pressure at the end of the hopper opening");
  return s;
}

std::shared_ptr<Schema> feed_numerics_section() {
  auto s = std::make_shared<Schema>(
      "Numerics of feed-section runs: the outlet model's regularisation, insertion and measurement.");
  s->number(
       "zone_full_solid_fraction", open_closed(0.0, 1.0),
       "the zone pushes with the full p x A once it holds the granule mass of this solid fraction, "
       "proportionally less before (the body force per mass never exceeds p / (fraction rho_granule "
       "zone_length), so a few loose granules are not thrown upstream). Set it to the solid fraction "
       "the compacted channel reaches (summary: feed_section.segments[].solid_fraction); granules almost "
       "as large as the channel depth pack far below the bulk value")
      .defaults_to("0.55");
  s->quantity("zone_release_speed", u::kVelocity, positive(), "m/s",
              "a granule the zone pushes upstream feels less force the faster it goes, none at this speed: "
              "the outlet holds material back, it does not throw it; of the order of the barrel's surface "
              "speed, since granules in the sheared plug jiggle at a good part of it (at 0.05 m/s the "
              "quickstart's zone applied 39 % of the set force, at 0.5 m/s 58 %)")
      .defaults_to("0.5 m/s");
  s->quantity("pressure_ramp_time", u::kTime, non_negative(), "ms",
              "the back pressure rises linearly from 0 over this time at the start (the channel compacts "
              "instead of being hit)")
      .defaults_to("20 ms");
  s->quantity("insertion_interval", u::kTime, positive(), "ms", "time between insertion rounds")
      .defaults_to("1 ms");
  s->integer("segments_per_lead", closed(1, 16), "axial segments per lead for the power analysis")
      .defaults_to("1");
  s->quantity("sample_interval", u::kTime, positive(), "ms",
              "time between contact samples (power estimator, stress and fill profiles)")
      .defaults_to("0.5 ms");
  s->integer("stationarity_bins", closed(4, 1000),
             "the measurement window is cut into this many bins for the stationarity test")
      .defaults_to("8");
  return s;
}

namespace {
// The wall material exists and has its pair with the granule material.
void require_material_pair(const ResolvedCase& c, const std::string& key) {
  require_material(c, key);
  if (!c.has("granules.material")) return;
  const std::string& g = c.text("granules.material");
  if (!has_pair(c, g, c.text(key)))
    c.fail(key, fmt::format("the pair [{}, {}] is missing under 'interactions'", g, c.text(key)));
}
// Every wall material a feed run's granules touch: screw, barrel, end plate, hopper, outlet plate.
std::vector<std::string> wall_materials(const ResolvedCase& c) {
  std::vector<std::string> m{c.text("screw.material"), c.text("barrel.material")};
  for (const char* key : {"barrel.end_plate_material", "hopper.material", "outlet.plate.material"})
    if (c.has(key)) m.push_back(c.text(key));
  return m;
}
}  // namespace

void check_feed(const ResolvedCase& c, const std::string& /*section*/) {
  const bool screw = c.has_section("screw"), barrel = c.has_section("barrel"),
             outlet = c.has_section("outlet");
  if (!screw && !barrel && !outlet && !c.has_section("block_flow")) return;
  if (!screw || !barrel || !outlet)
    c.fail(screw ? (barrel ? "outlet" : "barrel") : "screw",
           "a feed-section case needs the sections screw, barrel and outlet together");
  if (!c.has("granules.material")) c.fail("granules", "a feed-section case needs the `granules` section");
  require_material_pair(c, "screw.material");
  require_material_pair(c, "barrel.material");
  if (c.has("barrel.end_plate_material")) require_material_pair(c, "barrel.end_plate_material");
  if (c.has_section("hopper")) {
    require_material_pair(c, "hopper.material");
    if (!(c.si("hopper.fill_level") <= c.si("hopper.height")))
      c.fail("hopper.fill_level",
             fmt::format("must be at most the hopper height ({:g} mm)", c.si("hopper.height") * 1e3));
  }
  if (c.has_section("feed_run")) {
    if (!c.has_section("hopper")) c.fail("feed_run", "running the feed section needs the `hopper` section");
    if (c.text("outlet.back_pressure_by") == "plate") {
      if (!c.has_section("outlet.plate"))
        c.fail("outlet.back_pressure_by", "`plate` needs the section outlet.plate");
      if (c.has("outlet.plate.material")) require_material_pair(c, "outlet.plate.material");
    } else if (!c.has("outlet.zone_length")) {
      c.fail("outlet", "running the feed section needs `zone_length` (the back-pressure zone)");
    }
    if (!c.has("gravity")) c.fail("feed_run", "running the feed section needs `gravity`");
    if (!(c.si("feed_run.measure_after") < c.si("feed_run.duration")))
      c.fail("feed_run.measure_after",
             fmt::format("must be before the end of the run ({:g} s)", c.si("feed_run.duration")));
    if (c.has_section("shear_bed")) c.fail("feed_run", "a case is either a shear bed or a feed section");
  }
  require_yield_strengths(c, wall_materials(c));
  const double D = c.si("screw.diameter"), h = c.si("screw.channel_depth");
  if (!(2.0 * h < D))
    c.fail("screw.channel_depth", fmt::format("must be less than D/2 = {:g} mm", 0.5e3 * D));
  if (!(c.si("screw.flight_width") < c.si("screw.lead")))
    c.fail("screw.flight_width", "must be less than the lead");
  // Granules must not wedge into the clearance (docs/physics/screw-geometry-and-block-flow.md#geometry):
  // pellets by their smallest sphere.
  const double r_min =
      0.5 * c.si("granules.diameter") * (1.0 - c.si("granules.diameter_limit")) * smallest_sphere_fraction(c);
  if (!(c.si("screw.flight_clearance") < r_min))
    c.fail("screw.flight_clearance",
           fmt::format("must be smaller than the smallest granule radius ({:.4g} mm{})", r_min * 1e3,
                       c.text("granules.shape") == "sphere" ? "" : ", the smallest sphere of a pellet"));
  check_feed_fit(c);
  if (c.has_section("barrel.grooves")) {
    if (c.text("barrel.grooves.kind") == "helical" && !c.has("barrel.grooves.lead"))
      c.fail("barrel.grooves", "helical grooves need `lead`");
    const double gap = std::numbers::pi * (D + 2 * c.si("screw.flight_clearance")) /
                       static_cast<double>(c.integer("barrel.grooves.count"));
    if (!(c.si("barrel.grooves.width") < gap))
      c.fail("barrel.grooves.width",
             fmt::format("grooves would overlap: width must be below {:.4g} mm", gap * 1e3));
    // An axial groove at an edge of the hopper window runs under the hopper's side wall, which the model's
    // plane walls cannot represent (a granule in it would meet the wall's plane): every groove must be inside
    // the window or clear of its edges by its half width and a granule radius. Grooves are at lab angles
    // 2 pi k / count from +x (k = 0 ...); the window spans pi/2 +- half its opening.
    if (c.text("barrel.grooves.kind") == "axial") {
      const int n = static_cast<int>(c.integer("barrel.grooves.count"));
      const double Rb = 0.5 * D + c.si("screw.flight_clearance");
      const double half = 0.5 * c.si("barrel.hopper_opening_angle");
      const double r_max = 0.5 * c.si("granules.diameter") * (1.0 + c.si("granules.diameter_limit"));
      const double reach = 0.5 * c.si("barrel.grooves.width") / Rb + r_max / Rb;
      const double edges[2] = {0.5 * std::numbers::pi - half, 0.5 * std::numbers::pi + half};
      // the first groove on an edge for `count` grooves, or -1
      auto on_edge = [&](int count) {
        for (int k = 0; k < count; ++k)
          for (double edge : edges)
            if (std::abs(2 * std::numbers::pi * k / count - edge) < reach) return k;
        return -1;
      };
      if (const int k = on_edge(n); k >= 0) {
        std::string fits;
        for (int m = 1; m <= 64; ++m)
          if (on_edge(m) < 0 && std::numbers::pi * 2 * Rb / m > c.si("barrel.grooves.width"))
            fits += (fits.empty() ? "" : ", ") + std::to_string(m);
        const double th = 2 * std::numbers::pi * k / n;
        const double edge = std::abs(th - edges[0]) < reach ? edges[0] : edges[1];
        c.fail(
            "barrel.grooves.count",
            fmt::format("groove {} at {:.4g} deg lies on the hopper window's edge at {:.4g} deg (within "
                        "{:.3g} deg: half its width and a granule radius), where it would run under the "
                        "hopper's side wall; counts that put every groove inside the window or clear of its "
                        "edges here: {}",
                        k, th * 180 / std::numbers::pi, edge * 180 / std::numbers::pi,
                        reach * 180 / std::numbers::pi, fits.empty() ? "none" : fits));
      }
    }
  }
}

}  // namespace gt::config
