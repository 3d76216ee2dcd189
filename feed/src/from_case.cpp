// SPDX-License-Identifier: MIT
#include "granutherm/feed/from_case.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <numbers>

#include "granutherm/config/feed_fit.hpp"
#include "granutherm/coupling/dem_from_case.hpp"

namespace gt::feed {

using namespace gt::coupling;  // the DEM <-> heat layer below: FeedHeat, dem_from_case, granule frames

namespace {
double pair_friction(const config::ResolvedCase& c, const std::string& a, const std::string& b) {
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const std::string p = fmt::format("interactions[{}]", i);
    const auto& pair = c.words(p + ".between");
    if ((pair[0] == a && pair[1] == b) || (pair[0] == b && pair[1] == a))
      return c.si(p + ".sliding_friction");
  }
  c.fail("interactions", fmt::format("the pair [{}, {}] is missing", a, b));
}
}  // namespace

FeedWallMaterials read_feed_wall_materials(const config::ResolvedCase& c) {
  const DemMaterials mats = read_dem_materials(c);
  FeedWallMaterials w;
  w.barrel = mats.at(c.text("barrel.material"));
  w.screw = mats.at(c.text("screw.material"));
  w.end_plate = c.has("barrel.end_plate_material") ? mats.at(c.text("barrel.end_plate_material")) : w.barrel;
  w.hopper = mats.at(c.text("hopper.material"));
  w.plate = c.has("outlet.plate.material") ? mats.at(c.text("outlet.plate.material")) : w.barrel;
  return w;
}

FeedTimeStep feed_time_step(const config::ResolvedCase& c) {
  const DemMaterials mats = read_dem_materials(c);
  const FeedWallMaterials w = read_feed_wall_materials(c);
  const dem::ClumpTemplate tmpl = read_granule_template(c);
  // the template is at the mean diameter; the smallest granule scales it by 1 - diameter_limit
  const double d_min = c.si("granules.diameter") * (1.0 - c.si("granules.diameter_limit"));
  const double r_small = 0.5 * d_min * *std::min_element(tmpl.radius.begin(), tmpl.radius.end()) /
                         (0.5 * tmpl.reference_diameter);
  FeedTimeStep f;
  f.smallest_radius_m = r_small;
  f.step = dem::compute_time_step(mats.table, {mats.at(c.text("granules.material"))},
                                  {w.barrel, w.screw, w.end_plate, w.hopper, w.plate}, r_small,
                                  read_contact_model(c), c.si("numerics.dem.time_step_fraction"));
  return f;
}

FeedGeometry read_feed_geometry(const config::ResolvedCase& c) {
  FeedGeometry g;
  const double opening = c.si("barrel.hopper_opening_length");
  g.conveying_length_m = c.si("barrel.length_after_hopper");
  g.screw = config::read_screw_params(c);  // the one the case's fit checks built
  g.hopper = HopperWindow{.enabled = true,
                          .z_begin_m = 0.0,
                          .z_end_m = opening,
                          .half_angle_rad = 0.5 * c.si("barrel.hopper_opening_angle"),
                          .edge_radius_m = c.si("barrel.hopper_edge_radius")};
  if (g.hopper.edge_radius_m > 0.0) {  // the fillet's limits (ScrewBarrelGeometry), with the key named
    if (!(2.0 * g.hopper.edge_radius_m <= opening))
      c.fail("barrel.hopper_edge_radius",
             fmt::format("{:g} mm is more than half the opening's length ({:g} mm)",
                         g.hopper.edge_radius_m * 1e3, 0.5 * opening * 1e3));
    if (!(g.hopper.half_angle_rad < 0.5 * std::numbers::pi))
      c.fail("barrel.hopper_edge_radius",
             "a rounded edge needs barrel.hopper_opening_angle below 180 deg (at 180 deg the window's side "
             "walls are tangent to the bore: there is no edge); set 0 mm");
    if (c.has_section("barrel.grooves"))
      c.fail("barrel.hopper_edge_radius",
             "a rounded hopper edge in a grooved bore is not modelled; set 0 mm");
  }
  if (c.text("outlet.back_pressure_by") == "plate") {
    g.plate = true;
    g.flange = {.enabled = true, .z_m = g.screw.z_end_m + c.si("outlet.plate.chamber_length")};
    g.plate_max_opening_m = c.si("outlet.plate.max_opening");
    g.plate_max_speed_m_s = c.si("outlet.plate.max_speed");
  }
  if (c.has_section("barrel.grooves")) {
    g.grooves.kind = c.text("barrel.grooves.kind") == "axial" ? GrooveKind::axial : GrooveKind::helical;
    g.grooves.count = static_cast<int>(c.integer("barrel.grooves.count"));
    g.grooves.width_m = c.si("barrel.grooves.width");
    g.grooves.depth_m = c.si("barrel.grooves.depth");
    g.grooves.z_begin_m = 0.0;
    g.grooves.z_end_m = c.si("barrel.grooves.length");
    if (c.has("barrel.grooves.lead")) g.grooves.lead_m = c.si("barrel.grooves.lead");
  }
  return g;
}

double back_pressure_force(const FeedGeometry& g, const ScrewDerived& d, double p_back) {
  return g.plate ? p_back * d.annulus_area_m2 : p_back * d.channel_area_m2;
}

blockflow::PlugModel read_plug_model(const config::ResolvedCase& c, const FeedGeometry& g) {
  if (!c.has_section("block_flow"))
    c.fail("block_flow", "the block-flow baseline needs the `block_flow` section");
  blockflow::PlugModel m;
  m.geometry.screw_diameter_m = g.screw.diameter_m;
  m.geometry.lead_m = g.screw.lead_m;
  m.geometry.channel_depth_m = g.screw.channel_depth_m;
  m.geometry.flight_width_m = g.screw.flight_width_m;
  m.geometry.flight_clearance_m = g.screw.clearance_m;
  const std::string& gm = c.text("granules.material");
  m.barrel_friction = pair_friction(c, gm, c.text("barrel.material"));
  m.screw_friction = pair_friction(c, gm, c.text("screw.material"));
  // A grooved bush (docs/blockflow.md#grooved-bush): over the grooves' share of the circumference
  // phi = N w / (pi D_b) the plug slides on the granules held in the grooves, with the granules' own friction
  // f_i (the granule pair's sliding friction, an estimate of the bulk's internal friction), on the lands
  // with f_b: f_b' = (1 - phi) f_b + phi f_i over the grooved part of the conveying length. The plug's
  // largest build-up, B_max L, is linear in f_b, so the length-weighted mean of f_b' and f_b over the
  // conveying length gives the stall check exactly; the groove flanks' form closure is left out (the model
  // errs towards stalling).
  if (g.grooves.kind != GrooveKind::none) {
    const double bore_d = g.screw.diameter_m + 2.0 * g.screw.clearance_m;
    const double phi = std::min(1.0, g.grooves.count * g.grooves.width_m / (std::numbers::pi * bore_d));
    const double f_grooved = (1.0 - phi) * m.barrel_friction + phi * pair_friction(c, gm, gm);
    const double z0 = g.hopper.z_end_m, z1 = g.screw.z_end_m;
    const double grooved = std::clamp(g.grooves.z_end_m, z0, z1) - z0;
    m.barrel_friction = (grooved * f_grooved + (z1 - z0 - grooved) * m.barrel_friction) / (z1 - z0);
  }
  m.stress_ratio = c.si("block_flow.stress_ratio");
  m.bulk_density_kg_m3 = c.si("block_flow.bulk_density");
  m.screw_speed_rev_s = g.screw.speed_rev_s;  // the one conversion of screw.speed, read_feed_geometry's
  return m;
}

}  // namespace gt::feed
