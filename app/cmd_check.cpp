// SPDX-License-Identifier: MIT
// `granutherm check CASE.yaml`: validate the case and print what follows from it, so a user sees
// the time step, stiffnesses and defaults before spending hours of CPU.
#include <fmt/format.h>
#include <algorithm>

#include <cmath>
#include <map>
#include <numbers>

#include "check_other_files.hpp"
#include "commands.hpp"
#include "granutherm/common/progress.hpp"
#include "granutherm/config/case.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/config/feed_fit.hpp"
#include "granutherm/coupling/dem_from_case.hpp"
#include "granutherm/coupling/thermal_from_case.hpp"
#include "granutherm/dem/material.hpp"
#include "granutherm/feed/from_case.hpp"
#include "granutherm/shear_bed/shear_bed.hpp"
#include "granutherm/thermal/heat_partition.hpp"

namespace gt::app {

namespace {

struct CheckOptions {
  std::string case_file;
  std::vector<std::string> sets;
};

// Time step and cost of the granular dynamics: what the run will do before it does it.
void print_granules(const config::ResolvedCase& c) {
  const auto mats = coupling::read_dem_materials(c);
  const int g = mats.at(c.text("granules.material"));
  const dem::ClumpTemplate t = coupling::read_granule_template(c);
  const double r_min =
      *std::min_element(t.radius.begin(), t.radius.end()) * (1.0 - c.si("granules.diameter_limit"));
  // the run's own step: a feed section's (every wall material it adds: barrel, screw, end plate, hopper),
  // the shear bed's (its smallest sampled sphere), or for a case that cannot run yet the granules' alone
  const dem::TimeStepInfo ts =
      c.has_section("screw") && c.has_section("hopper") ? feed::feed_time_step(c).step
      : c.has_section("shear_bed")
          ? shear_bed::shear_bed_time_step(c)
          : dem::compute_time_step(mats.table, {g}, {}, r_min, coupling::read_contact_model(c),
                                   c.si("numerics.dem.time_step_fraction"));
  fmt::print("\ngranule template ({}, at the mean diameter {:.4g} mm)\n",
             dem::ClumpTemplate::kind_name(t.kind), t.reference_diameter * 1e3);
  if (t.kind != dem::ClumpTemplate::Kind::sphere) {
    if (t.kind == dem::ClumpTemplate::Kind::clump)
      fmt::print("  spheres                   {}\n", t.radius.size());
    else
      fmt::print("  spheres                   {} ({} along the axis x {} per layer)\n", t.radius.size(),
                 t.axial_count, t.section_count);
    for (size_t k = 0; k < t.radius.size(); ++k)
      fmt::print("    offset ({:+.4f}, {:+.4f}, {:+.4f}) mm, radius {:.4f} mm\n", t.offset[k].x * 1e3,
                 t.offset[k].y * 1e3, t.offset[k].z * 1e3, t.radius[k] * 1e3);
    if (t.kind == dem::ClumpTemplate::Kind::cylinder ||
        t.kind == dem::ClumpTemplate::Kind::elliptical_cylinder)
      fmt::print(
          "  length L                  {:.4g} mm (L/D = {:.3g}); symmetric-difference volume of the axial "
          "fit "
          "{:.3f} of the true solid\n",
          t.length * 1e3, t.length / t.reference_diameter, t.shape_error);
    if (t.kind == dem::ClumpTemplate::Kind::elliptical_cylinder)
      fmt::print(
          "  cross-section             a/b = {:.3g}; largest deviation of the sphere envelope from the "
          "ellipse {:.2f} % of b (limit {:.2f} %)\n",
          t.aspect_ratio, 100.0 * t.envelope_deviation,
          100.0 * c.si("numerics.multisphere.envelope_tolerance"));
    fmt::print("  sphere-union volume       {:.4g} mm^3 ({:.3f} of the volume that gives the mass)\n",
               t.union_volume * 1e9, t.union_volume / t.volume);
  }
  const dem::BodyShape body = t.body(mats.table[g].density);
  fmt::print("  mass, centre, inertia     {}\n", t.mass_method());
  fmt::print("  mass                      {:.4g} mg; principal inertia ({:.4g}, {:.4g}, {:.4g}) kg m^2\n",
             body.mass * 1e6, body.inertia.x, body.inertia.y, body.inertia.z);
  fmt::print("\ngranular dynamics\n");
  fmt::print("  smallest sphere radius    {:.4g} mm\n", r_min * 1e3);
  fmt::print("  Rayleigh time             {:.4g} s (pi R sqrt(rho/G)/(0.1631 nu + 0.8766))\n", ts.rayleigh_s);
  if (ts.spring_limit_s > 0)
    fmt::print("  spring stability limit    {:.4g} s (0.2 pi sqrt(m*/K2))\n", ts.spring_limit_s);
  fmt::print("  time step                 {:.4g} s ({:g} x Rayleigh, limited by {})\n", ts.chosen_s,
             ts.rayleigh_fraction, ts.limited_by);
  if (c.has_section("shear_bed")) {
    const double n =
        static_cast<double>(c.integer("shear_bed.granule_count")) * static_cast<double>(t.radius.size());
    const double steps = shear_bed::shear_bed_duration(c) / ts.chosen_s;
    // ~4e6 particle-steps/s per core measured on the B1 bed (bench/), an estimate only.
    constexpr double kRatePerCore = 4e6;
    fmt::print("  spheres                   {:.0f}; memory about {:.1f} MB\n", n, n * 1.0e3 / 1e6);
    fmt::print("  steps                     {:.4g} ({:.3g} particle-steps); run time about {} on 2 cores\n",
               steps, steps * n, gt::format_duration(steps * n / (2 * kRatePerCore)));
  }
}

// Thermal data at 25 degC and the friction-heat split of each pair
// (docs/physics/heat.md#friction-heat-partition).
void print_thermal(const config::ResolvedCase& c) {
  constexpr double kT = 298.15;
  std::map<std::string, thermal::Material> mats;
  for (const auto& m : c.names("materials"))
    if (coupling::has_thermal_material(c, m)) mats.emplace(m, coupling::read_thermal_material(c, m));
  if (mats.empty()) return;
  fmt::print("\nthermal properties at 25 degC\n");
  for (const auto& [name, m] : mats)
    fmt::print(
        "  {:<10} c_p = {:.4g} J/(kg K), k = {:.3g} W/(m K), effusivity {:.4g} W s^0.5/(m^2 K), "
        "diffusivity {:.3g} m^2/s\n",
        name, m.cp(kT), m.k(kT), m.effusivity(kT), m.diffusivity(kT));
  thermal::HeatPartition partition;
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const auto& pair = c.words(fmt::format("interactions[{}].between", i));
    if (!mats.count(pair[0]) || !mats.count(pair[1])) continue;
    fmt::print("  friction heat {}-{}: {:.3f} to {}, {:.3f} to {}\n", pair[0], pair[1],
               partition.share_first(mats.at(pair[0]), mats.at(pair[1]), kT), pair[0],
               1.0 - partition.share_first(mats.at(pair[0]), mats.at(pair[1]), kT), pair[1]);
  }
}

// The feed section: geometry that follows from the case, and what block-flow theory says of it.
void print_feed(const config::ResolvedCase& c) {
  namespace bf = blockflow;
  constexpr double kDeg = 180.0 / std::numbers::pi;
  const feed::FeedGeometry g = feed::read_feed_geometry(c);
  const std::string& gm = "materials." + c.text("granules.material");
  const feed::ScrewDerived d =
      feed::derived_quantities(g.screw, c.si(gm + ".density"), c.si(gm + ".shear_modulus"));
  fmt::print("\nfeed section\n");
  fmt::print("  screw speed               {:.4g} rpm = {:.4g} rev/s; Pi_N = N D sqrt(rho/G) = {:.4g}\n",
             g.screw.speed_rev_s * 60.0, g.screw.speed_rev_s, d.pi_n);
  fmt::print("  helix angle               barrel {:.2f} deg, mean {:.2f} deg, root {:.2f} deg\n",
             d.helix_angle_barrel_rad * kDeg, d.helix_angle_mean_rad * kDeg, d.helix_angle_root_rad * kDeg);
  fmt::print("  channel width             barrel {:.3g} mm, mean {:.3g} mm, root {:.3g} mm\n",
             d.channel_width_barrel_m * 1e3, d.channel_width_mean_m * 1e3, d.channel_width_root_m * 1e3);
  fmt::print("  channel                   cross-section {:.4g} mm^2, free volume per turn {:.4g} cm^3\n",
             d.channel_area_m2 * 1e6, d.channel_volume_per_turn_m3 * 1e6);
  fmt::print("  screw length              {:.4g} mm ({:.3g} mm under the hopper opening)\n",
             g.screw.z_end_m * 1e3, g.hopper.z_end_m * 1e3);
  {  // what the fit rules compared (config/src/feed_fit.cpp)
    const config::FeedFit f = config::feed_fit(c);
    fmt::print(
        "  granule fit               largest granule {:.4g} x {:.4g} x {:.4g} mm; channel {:.4g} mm root to "
        "bore x {:.4g} mm between the flights; hopper window {:.4g} x {:.4g} mm\n",
        f.largest[0] * 1e3, f.largest[1] * 1e3, f.largest[2] * 1e3, f.channel_depth * 1e3,
        f.channel_width * 1e3, f.window_length * 1e3, f.window_width * 1e3);
  }
  {  // the back pressure: zone or plate, and the force it sets
    const double p_out = c.si("outlet.back_pressure");
    if (g.plate) {
      const double A = d.annulus_area_m2;  // pi (R_b^2 - R_s^2)
      fmt::print(
          "  outlet                    pressure plate: {:.4g} bar x annulus {:.4g} mm^2 = {:.4g} N, seat "
          "{:.4g} mm "
          "beyond the flight's end, opening at most {:.3g} mm, at most {:.3g} m/s; material {}\n",
          p_out * 1e-5, A * 1e6, feed::back_pressure_force(g, d, p_out),
          (g.flange.z_m - g.screw.z_end_m) * 1e3, g.plate_max_opening_m * 1e3, g.plate_max_speed_m_s,
          c.has("outlet.plate.material") ? c.text("outlet.plate.material")
                                         : c.text("barrel.material") + " (the barrel's)");
    } else if (c.has("outlet.zone_length")) {
      fmt::print(
          "  outlet                    zone of {:.3g} mm: {:.4g} bar x channel {:.4g} mm^2 = {:.4g} N ({})\n",
          c.si("outlet.zone_length") * 1e3, p_out * 1e-5, d.channel_area_m2 * 1e6,
          feed::back_pressure_force(g, d, p_out), c.text("outlet.zone_force"));
    }
  }
  if (c.has_section("feed_run") && c.has_section("hopper")) {
    // Cost estimate: channel and hopper at a solid fraction of 0.55, the speed measured on 1 core (README).
    constexpr double kRate =
        4.0e6;  // particle-steps/s, one core: the quickstart ran at 3.6-5.0e6 (bench/README.md)
    const double dg = c.si("granules.diameter");
    const double vg = std::numbers::pi / 6.0 * dg * dg * dg;
    const double hopper = 2.0 * (0.5 * g.screw.diameter_m) * std::sin(g.hopper.half_angle_rad) *
                          g.hopper.z_end_m * c.si("hopper.fill_level");
    const double n = 0.55 * (d.channel_area_m2 * g.screw.z_end_m + hopper) / vg;
    const dem::TimeStepInfo ts = feed::feed_time_step(c).step;
    const double steps = c.si("feed_run.duration") / ts.chosen_s;
    const double rev = 2.0 * std::numbers::pi / c.si("screw.speed");
    fmt::print(
        "  granules (estimate)       about {:.0f} when full (solid fraction 0.55), memory about {:.0f} MiB\n",
        n, n * 1.1e3 / (1 << 20) + 20.0);
    fmt::print(
        "  run cost (estimate)       {:.3g} steps of {:.3g} s = {:.3g} particle-steps; {:.3g} screw "
        "revolutions; about "
        "{:.0f} min on one core at {:.2g} particle-steps/s\n",
        steps, ts.chosen_s, steps * n, c.si("feed_run.duration") / rev, steps * n / kRate / 60.0, kRate);
  }
  if (!c.has_section("block_flow")) {
    fmt::print("  block-flow baseline       not evaluated (no `block_flow` section)\n");
    return;
  }
  const bf::PlugModel m = feed::read_plug_model(c, g);
  const double p_in = c.si("block_flow.intake_pressure"), p_out = c.si("outlet.back_pressure");
  const bf::StallCheck s = bf::stall_check(m, p_in, p_out, g.conveying_length_m);
  fmt::print(
      "  block flow (Darnell-Mol)  f_barrel {:.3g}, f_screw {:.3g}, K {:.3g}, rho_bulk {:.4g} kg/m^3\n",
      m.barrel_friction, m.screw_friction, m.stress_ratio, m.bulk_density_kg_m3);
  fmt::print("  stall check               {}\n", s.message);
  if (s.can_build) {
    const bf::PowerSplit p = bf::power(m, p_in, p_out, g.conveying_length_m);
    fmt::print(
        "  block-flow answer         phi = {:.2f} deg, throughput {:.4g} kg/h, drive {:.4g} W "
        "(barrel {:.4g}, screw {:.4g}, pressure {:.4g}), torque {:.4g} N m, {:.4g} J/g\n",
        p.phi_rad * kDeg, p.mass_flow_kg_s * 3600.0, p.drive_w, p.barrel_w, p.screw_w, p.press_w, p.torque_nm,
        p.specific_energy_j_kg * 1e-3);
  }
}

int run_check(const CheckOptions& opt) {
  if (const std::optional<int> other = check_other_file(opt.case_file, opt.sets)) return *other;
  std::vector<config::Override> overrides;
  for (const auto& s : opt.sets) overrides.push_back(config::parse_override(s));
  const config::ResolvedCase c = config::load_case(opt.case_file, config::case_schema(), overrides);

  fmt::print("case {} ({}): valid\n", c.text("case.name"), opt.case_file);
  if (c.has_section("screw"))  // legal, but of little use: said before anything else
    for (const auto& w : config::feed_fit_warnings(c)) fmt::print("warning: {}\n", w);
  fmt::print("\nmaterials\n");
  for (const auto& m : c.names("materials")) {
    const std::string p = "materials." + m;
    const double rho = c.si(p + ".density"), G = c.si(p + ".shear_modulus"), nu = c.si(p + ".poisson_ratio");
    const double E = 2.0 * G * (1.0 + nu);
    fmt::print("  {:<10} E = 2G(1+nu) = {:.4g} Pa, shear-wave speed sqrt(G/rho) = {:.4g} m/s\n", m, E,
               std::sqrt(G / rho));
  }
  fmt::print("\ncontact pairs\n");
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const std::string p = fmt::format("interactions[{}]", i);
    const auto& pair = c.words(p + ".between");
    auto mat = [&](const std::string& n, const char* k) { return c.si("materials." + n + "." + k); };
    const double E1 = 2 * mat(pair[0], "shear_modulus") * (1 + mat(pair[0], "poisson_ratio"));
    const double E2 = 2 * mat(pair[1], "shear_modulus") * (1 + mat(pair[1], "poisson_ratio"));
    const double nu1 = mat(pair[0], "poisson_ratio"), nu2 = mat(pair[1], "poisson_ratio");
    // Effective moduli of Hertz-Mindlin contact (Johnson 1985): 1/E* = sum (1-nu^2)/E, 1/G* = sum (2-nu)/G.
    const double Estar = 1.0 / ((1 - nu1 * nu1) / E1 + (1 - nu2 * nu2) / E2);
    const double Gstar =
        1.0 / ((2 - nu1) / mat(pair[0], "shear_modulus") + (2 - nu2) / mat(pair[1], "shear_modulus"));
    fmt::print("  {}-{}: e = {:g}, mu = {:g}, mu_r = {:g}; E* = {:.4g} Pa, G* = {:.4g} Pa\n", pair[0],
               pair[1], c.si(p + ".restitution"), c.si(p + ".sliding_friction"),
               c.si(p + ".rolling_friction"), Estar, Gstar);
  }
  if (c.has("granules.material")) print_granules(c);
  if (c.has_section("screw")) print_feed(c);
  print_thermal(c);
  fmt::print("\ndefaults applied ({})\n", c.defaults_applied().size());
  for (const auto& d : c.defaults_applied()) fmt::print("  {}\n", d);
  return 0;
}

}  // namespace

void register_check(CLI::App& app, Action& action) {
  auto opt = std::make_shared<CheckOptions>();
  auto* cmd = app.add_subcommand("check", "validate a case file and print derived quantities");
  cmd->add_option("case", opt->case_file, "case file (YAML)")->required();
  cmd->add_option("--set", opt->sets, "override a key: --set key.path=value (same validation)");
  cmd->callback([&action, opt] { action = [opt] { return run_check(*opt); }; });
}

}  // namespace gt::app
