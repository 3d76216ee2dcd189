// SPDX-License-Identifier: MIT
// granutherm's case-file schema. Physical parameters are always required (no silent defaults);
// numerics and output keys have defaults, which `granutherm check` lists.
#include "granutherm/config/case_schema.hpp"

#include <fmt/format.h>

#include <set>

#include "granutherm/config/case.hpp"
#include "granutherm/config/feed_schema.hpp"
#include "granutherm/config/heat_schema.hpp"

namespace gt::config {

namespace u = gt::units;

namespace {
std::shared_ptr<Schema> table_entry(u::Dimension dim, const std::string& unit, const std::string& what);
}  // namespace

// Thermal properties of a material: from the built-in library (docs/physics/materials.md) or given, or
// both (a given property replaces the library's).
std::shared_ptr<Schema> thermal_entry() {
  auto s = std::make_shared<Schema>(
      "Thermal properties. `library` starts from a built-in table (PA6, HDPE, LDPE, PP, PS, steel, water; "
      "sources in docs/thermal.md); a property given here replaces the library's.");
  s->choice("library", {"PA6", "HDPE", "LDPE", "PP", "PS", "steel", "water"}, "built-in c_p(T), k(T) tables")
      .optional();
  s->quantity("specific_heat", u::kSpecificHeat, positive(), "J/(kg K)", "constant specific heat c_p")
      .optional();
  s->section("specific_heat_table", table_entry(u::kSpecificHeat, "J/(kg K)", "specific heat"), "c_p(T)")
      .optional();
  s->quantity("thermal_conductivity", u::kThermalConductivity, positive(), "W/(m K)",
              "constant conductivity k")
      .optional();
  s->section("thermal_conductivity_table", table_entry(u::kThermalConductivity, "W/(m K)", "conductivity"),
             "k(T)")
      .optional();
  s->string("source", "where the thermal data come from").optional();
  return s;
}

namespace {

std::shared_ptr<Schema> case_section() {
  auto s = std::make_shared<Schema>("What this case is.");
  s->string("name", "short name of the case, used in outputs");
  s->string("description", "what the case models and why it is set up this way").optional();
  return s;
}

// A property as a function of temperature: knots (absolute temperatures) and values, linear between.
std::shared_ptr<Schema> table_entry(u::Dimension dim, const std::string& unit, const std::string& what) {
  auto s = std::make_shared<Schema>("A " + what + " table: linear between knots, constant beyond the ends.");
  s->temperature_list("temperatures", "knot temperatures, strictly increasing, e.g. [20 degC, 100 degC]");
  s->quantity_list("values", dim, positive(), unit, what + " at each knot");
  return s;
}

// Mechanical and thermal properties of one material: a granule polymer or a wall steel.
std::shared_ptr<Schema> material_entry() {
  auto s = std::make_shared<Schema>(
      "Materials by name (granule polymers and wall steels). Sources for the seed study's values: "
      "seed paper table (G, nu, rho; docs/physics/seed-parameters.md); thermal data: "
      "docs/physics/materials.md.");
  s->quantity("density", u::kDensity, positive(), "kg/m^3", "mass density of the solid");
  s->quantity("shear_modulus", u::kPressure, positive(), "MPa",
              "shear modulus G (the real value; no stiffness scaling)");
  s->number("poisson_ratio", closed_open(0.0, 0.5), "Poisson's ratio nu");
  s->quantity(
       "yield_strength", u::kPressure, positive(), "MPa",
       "yield strength Y: required by the hysteretic contact law (K1 = 5 R* min(Y1, Y2)) for every material "
       "that touches, and by heat (contact conduction's plastic radius sqrt(F_n/(3 pi Y))) for the "
       "granule and wall materials; Hertz-Mindlin's mechanics do not use it")
      .optional();
  s->string("yield_strength_source", "where the yield strength comes from (datasheet, test, paper)")
      .optional();
  s->section("thermal", thermal_entry(), "thermal properties (needed where heat is modelled)").optional();
  return s;
}

std::shared_ptr<Schema> interaction_entry() {
  auto s = std::make_shared<Schema>(
      "Contact properties per material pair (granule-granule, granule-wall). Each pair appears once; "
      "order within a pair does not matter.");
  s->string_list("between", "the two materials of the pair, e.g. [PA6, steel]");
  s->number("restitution", open_closed(0.0, 1.0), "coefficient of restitution e (0 < e <= 1)");
  s->number("sliding_friction", non_negative(), "Coulomb sliding friction coefficient mu");
  s->number("rolling_friction", non_negative(), "rolling friction coefficient mu_r");
  return s;
}

std::shared_ptr<Schema> granules_section() {
  auto s = std::make_shared<Schema>(
      "The granules. Diameters follow a normal distribution truncated at +-diameter_limit of the mean "
      "(seed paper: limits at 5 % of the diameter).");
  s->string("material", "name of the granule material under `materials`");
  s->choice(
      "shape", {"sphere", "cylinder", "elliptical_cylinder", "clump"},
      "granule shape: sphere; cylinder (spheres on its axis); elliptical_cylinder (layers of spheres that "
      "reproduce the elliptical cross-section); clump (the spheres of `clump_spheres`). Rigid multi-sphere "
      "bodies: docs/multisphere.md");
  s->quantity("diameter", u::kLength, positive(), "mm",
              "mean diameter (sphere, cylinder; elliptical_cylinder: the minor axis 2b; clump: the unit of "
              "`clump_spheres`); the size distribution scales the whole template");
  s->number("length_ratio", open_closed(0.0, 10.0),
            "cylinder, elliptical_cylinder (required there): length / diameter (L/D)")
      .optional();
  s->number("aspect_ratio", closed(1.0, 3.0),
            "elliptical_cylinder (required there): cross-section aspect ratio a/b")
      .optional();
  s->integer(
       "sphere_count", closed(1, 20),
       "cylinder: spheres on the axis; elliptical_cylinder: layers along the axis; absent: chosen from L/D "
       "for numerics.multisphere.volume_tolerance")
      .optional();
  s->number_list(
       "clump_spheres", Range{},
       "clump: x y z r per sphere, in units of `diameter` (mass and inertia by numerical integration "
       "of the union)")
      .optional();
  s->number("diameter_sd", non_negative(),
            "standard deviation of the diameter, relative to the mean (e.g. 2.5 %)");
  s->number("diameter_limit", closed_open(0.0, 0.5),
            "truncation of the distribution, relative to the mean (e.g. 5 %)");
  return s;
}

std::shared_ptr<Schema> contact_section() {
  auto s = std::make_shared<Schema>(
      "Contact laws (docs/physics/contact-laws.md; defaults and why: docs/dem.md). The hysteretic law needs "
      "`yield_strength` for every material that touches.");
  s->choice("normal_law", {"hysteretic", "hertz_mindlin"},
            "hysteretic: Walton-Braun elasto-plastic spring (EDEM's, the seed study's); hertz_mindlin: "
            "Hertz with damping from the restitution (LIGGGHTS')")
      .defaults_to("hysteretic");
  s->choice(
       "tangential_stiffness", {"linear", "mindlin"},
       "hysteretic law's tangential spring: linear k_t = ratio x K1, or Mindlin k_t = 8 G* sqrt(R* delta) "
       "(Hertz-Mindlin always uses Mindlin)")
      .defaults_to("linear");
  s->number("tangential_stiffness_ratio", open_closed(0.0, 10.0), "k_t / K1 for the linear rule")
      .defaults_to("0.2857142857142857");
  s->choice(
       "hysteretic_loading", {"edem", "tabor"},
       "hysteretic law's loading stiffness K1: edem, 5 R* min(Y1, Y2) (EDEM's Hysteretic Spring, the seed "
       "study's); tabor, 6 pi R* min(Y1, Y2), a fully plastic contact at Tabor's mean pressure 3 Y "
       "(docs/physics/contact-laws.md#loading-stiffness)")
      .defaults_to("edem");
  s->choice("rolling_resistance", {"cdt", "epsd", "none"},
            "cdt: constant directional torque (EDEM standard rolling friction); epsd: elastic-plastic "
            "spring-dashpot")
      .defaults_to("cdt");
  return s;
}

std::shared_ptr<Schema> shear_bed_section() {
  auto s = std::make_shared<Schema>(
      "A bed of granules sheared under pressure between a fixed bottom and a sliding top: the bottom wall "
      "slides in +x, a servo-controlled top plate holds the normal pressure; x and y are periodic. The bed "
      "first settles and compacts (bottom at rest), then is sheared; answers are averaged over the shear "
      "time.");
  s->quantity("length", u::kLength, positive(), "mm", "periodic length in x (sliding direction)");
  s->quantity("width", u::kLength, positive(), "mm", "periodic width in y");
  s->integer("granule_count", closed(1, 1e7), "number of granules");
  s->string("wall_material", "material of both walls (under `materials`)");
  s->quantity("normal_pressure", u::kPressure, positive(), "MPa", "pressure held by the top plate");
  s->quantity("sliding_speed", u::kVelocity, non_negative(), "m/s", "speed of the bottom wall in +x");
  s->quantity("compaction_time", u::kTime, non_negative(), "ms", "settling and compaction before shearing");
  s->quantity("shear_time", u::kTime, positive(), "ms", "shearing time: the measurement window");
  s->quantity("plate_max_speed", u::kVelocity, positive(), "m/s",
              "servo: the plate moves at most this fast (v = v_max (F_target - F)/F_target)")
      .defaults_to("0.5 m/s");
  return s;
}

std::shared_ptr<Schema> numerics_section() {
  auto dem = std::make_shared<Schema>("Numerics of the granular dynamics.");
  dem->number("time_step_fraction", open_closed(0.0, 1.0),
              "time step as a fraction of the Rayleigh time of the smallest sphere (EDEM practice: 0.2)")
      .defaults_to("0.2");
  dem->number("neighbor_skin_fraction", open_closed(0.0, 1.0),
              "Verlet skin as a fraction of the smallest sphere diameter")
      .defaults_to("0.1");
  // what stops a run and what is only recorded (dem/guards.hpp, docs/dem.md "Guards and pinches")
  dem->number("max_overlap_fraction", open_closed(0.0, 1.0),
              "a contact overlap beyond this fraction of the smaller radius stops the run with a diagnosis "
              "(at 1 a granule's centre reaches the surface it presses on: the limit of a stable contact)")
      .defaults_to("1");
  dem->number("pinch_overlap_fraction", open_closed(0.0, 1.0),
              "a contact-step with an overlap beyond this fraction of the smaller radius (and below "
              "max_overlap_fraction) is a pinch: counted and reported (where, with which surface, the energy "
              "dissipated in it), the run goes on; at or above max_overlap_fraction none is recorded")
      .defaults_to("0.3");
  dem->number("max_energy_error", open_closed(0.0, 1.0),
              "energy from no source beyond this fraction of the energy turnover stops the run with a "
              "diagnosis: the energy ledger's residual, or the total dissipation falling (kinetic energy "
              "growing by itself, a time step too large)")
      .defaults_to("0.02");
  auto ms = std::make_shared<Schema>("How multi-sphere templates are built (docs/multisphere.md).");
  ms->number(
        "volume_tolerance", open_closed(0.0, 1.0),
        "automatic sphere count: the smallest count whose symmetric-difference volume with the true cylinder "
        "is within this fraction of the 10-sphere optimum")
      .defaults_to("0.02");
  ms->number("envelope_tolerance", open_closed(0.0, 0.5),
             "elliptical_cylinder: largest deviation of the sphere envelope from the ellipse, fraction of b")
      .defaults_to("0.03");
  auto s = std::make_shared<Schema>(
      "Numerical settings. Every key has a default; `granutherm check` lists those applied.");
  s->section("dem", dem, "granular dynamics numerics").defaults_to("{}");
  s->section("multisphere", ms, "multi-sphere pellet templates").defaults_to("{}");
  s->section("feed", feed_numerics_section(), "feed-section runs: outlet model, insertion, measurement")
      .defaults_to("{}");
  s->quantity(
       "coupling_interval", u::kTime, positive(), "ms",
       "DEM time between thermal updates (heat): each contact's dissipation is passed on every interval")
      .defaults_to("0.1 ms");
  s->quantity("checkpoint_interval", u::kTime, non_negative(), "s",
              "simulated time between checkpoints (OUT/checkpoint.bin, feed_run cases; docs/restart.md); one "
              "is also written at the end and on SIGINT/SIGTERM; 0 s: only then")
      .defaults_to("0.1 s");
  s->integer("seed", closed(0, 4294967295.0),
             "random seed (size distribution, insertion); same seed, same answer")
      .defaults_to("1");
  return s;
}

std::shared_ptr<Schema> output_section() {
  auto s = std::make_shared<Schema>("What is written and how often.");
  s->quantity("frame_interval", u::kTime, positive(), "ms",
              "simulated time between particle frames in run.h5")
      .defaults_to("1 ms");
  s->quantity("thermo_interval", u::kTime, positive(), "s",
              "wall-clock time between progress lines in batch logs")
      .defaults_to("5 s");
  s->quantity("timeseries_interval", u::kTime, positive(), "ms", "simulated time between time-series rows")
      .defaults_to("0.1 ms");
  return s;
}

// Every material that touches needs its pair, and the hysteretic law needs yield strengths.
void check_granules_and_walls(const ResolvedCase& c, const std::string& /*section*/) {
  if (!c.has("granules.material")) return;
  require_material(c, "granules.material");
  const std::string g = c.text("granules.material");
  std::vector<std::string> touching{g};
  if (!has_pair(c, g, g)) c.fail("interactions", fmt::format("the granule pair [{}, {}] is missing", g, g));
  if (c.has("shear_bed.wall_material")) {
    require_material(c, "shear_bed.wall_material");
    const std::string w = c.text("shear_bed.wall_material");
    if (!has_pair(c, g, w))
      c.fail("interactions", fmt::format("the granule-wall pair [{}, {}] is missing", g, w));
    touching.push_back(w);
  }
  require_yield_strengths(c, touching);
  const std::string& shape = c.text("granules.shape");
  if ((shape == "cylinder" || shape == "elliptical_cylinder") && !c.has("granules.length_ratio"))
    c.fail("granules.length_ratio", "shape: " + shape + " needs `length_ratio` (L/D)");
  if (shape == "elliptical_cylinder" && !c.has("granules.aspect_ratio"))
    c.fail("granules.aspect_ratio", "shape: elliptical_cylinder needs `aspect_ratio` (a/b)");
  if (c.text("granules.shape") == "clump") {
    if (!c.has("granules.clump_spheres"))
      c.fail("granules.clump_spheres",
             "shape: clump needs `clump_spheres: [x, y, z, r, ...]` (units of diameter)");
    const auto& v = c.list("granules.clump_spheres");
    if (v.empty() || v.size() % 4 != 0)
      c.fail("granules.clump_spheres", fmt::format("needs 4 numbers (x y z r) per sphere, got {}", v.size()));
    for (size_t k = 3; k < v.size(); k += 4)
      if (!(v[k] > 0)) c.fail("granules.clump_spheres", "sphere radii (every 4th number) must be > 0");
  }
  if (c.si("granules.diameter_limit") == 0.0 && c.si("granules.diameter_sd") > 0.0)
    c.fail("granules.diameter_limit", "a truncation limit of 0 leaves no room for diameter_sd > 0");
}

// Each thermal property comes from exactly one place, and tables are well formed.
void check_thermal(const ResolvedCase& c, const std::string& /*section*/) {
  for (const auto& m : c.names("materials")) {
    const std::string p = "materials." + m + ".thermal";
    if (!c.has_section(p)) continue;
    const bool lib = c.has(p + ".library");
    for (const std::string prop : {"specific_heat", "thermal_conductivity"}) {
      const bool constant = c.has(p + "." + prop), table = c.has_section(p + "." + prop + "_table");
      if (constant && table) c.fail(p + "." + prop, "give " + prop + " or " + prop + "_table, not both");
      if (!constant && !table && !lib)
        c.fail(p, "no " + prop + ": give `" + prop + "`, `" + prop + "_table` or a `library` material");
      if (table) {
        const std::string t = p + "." + prop + "_table";
        const auto& T = c.list(t + ".temperatures");
        if (c.list(t + ".values").size() != T.size())
          c.fail(t + ".values", fmt::format("needs one value per temperature ({} temperatures)", T.size()));
        for (size_t i = 1; i < T.size(); ++i)
          if (!(T[i] > T[i - 1])) c.fail(t + ".temperatures", "temperatures must increase strictly");
      }
    }
  }
}

// Pairs must name defined materials, once each.
void check_interactions(const ResolvedCase& c, const std::string& /*section*/) {
  const auto materials = c.names("materials");
  std::set<std::pair<std::string, std::string>> seen;
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const std::string p = fmt::format("interactions[{}].between", i);
    const auto& pair = c.words(p);
    if (pair.size() != 2) c.fail(p, "a pair names exactly two materials, e.g. [PA6, steel]");
    for (const auto& m : pair) {
      if (std::find(materials.begin(), materials.end(), m) == materials.end())
        c.fail(p, fmt::format("material '{}' is not defined under 'materials' (defined: {})", m,
                              fmt::join(materials, ", ")));
    }
    auto key = std::minmax(pair[0], pair[1]);
    if (!seen.insert({key.first, key.second}).second)
      c.fail(p, fmt::format("the pair [{}, {}] is given twice", pair[0], pair[1]));
  }
}

}  // namespace

void require_material(const ResolvedCase& c, const std::string& path) {
  const auto materials = c.names("materials");
  const std::string& m = c.text(path);
  if (std::find(materials.begin(), materials.end(), m) == materials.end())
    c.fail(path, fmt::format("material '{}' is not defined under 'materials' (defined: {})", m,
                             fmt::join(materials, ", ")));
}

bool has_pair(const ResolvedCase& c, const std::string& a, const std::string& b) {
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const auto& pair = c.words(fmt::format("interactions[{}].between", i));
    if (pair.size() == 2 && ((pair[0] == a && pair[1] == b) || (pair[0] == b && pair[1] == a))) return true;
  }
  return false;
}

void require_yield_strengths(const ResolvedCase& c, const std::vector<std::string>& touching) {
  if (!c.has("contact.normal_law") || c.text("contact.normal_law") != "hysteretic") return;
  for (const auto& m : touching)
    if (!c.has("materials." + m + ".yield_strength"))
      c.fail("materials." + m + ".yield_strength",
             "the hysteretic contact law needs yield_strength for material '" + m +
                 "' (K1 = 5 R* min(Y1, Y2), or 6 pi R* min(Y1, Y2) with contact.hysteretic_loading: tabor); "
                 "give "
                 "it with its source, or choose "
                 "contact.normal_law: hertz_mindlin");
}

const Schema& case_schema() {
  static const Schema schema = [] {
    Schema s(
        "A granutherm case file: YAML sections whose values carry units as strings "
        "(\"3 mm\", \"150 rpm\", \"100 bar\", \"25 degC\"); SI inside.");
    s.section("case", case_section(), "name and description");
    s.map("materials", material_entry(), "materials by name");
    s.list("interactions", interaction_entry(), "contact properties per material pair");
    s.section("granules", granules_section(), "the granules").optional();
    s.section("contact", contact_section(), "contact laws").defaults_to("{}");
    s.quantity("gravity", u::kAcceleration, non_negative(), "m/s^2",
               "gravitational acceleration, acting in -z in the shear bed and in -y (down) in the feed "
               "section, whose "
               "screw axis z is horizontal")
        .optional();
    s.section("shear_bed", shear_bed_section(), "a sheared granule bed (the DEM verification geometry)")
        .optional();
    s.section("heat", heat_section(), "heat: granule temperatures, walls, barrel, bath (optional)")
        .optional();
    s.section("screw", screw_section(), "the screw (feed-section cases)").optional();
    s.section("barrel", barrel_section(), "the barrel and its hopper opening (feed-section cases)")
        .optional();
    s.section("outlet", outlet_section(), "the outlet's back pressure (feed-section cases)").optional();
    s.section("block_flow", block_flow_section(), "block-flow baseline assumptions (feed-section cases)")
        .optional();
    s.section("hopper", hopper_section(), "the hopper above the opening (feed-section runs)").optional();
    s.section("feed_run", feed_run_section(), "simulating the feed section (feed-section runs)").optional();
    s.section("numerics", numerics_section(), "numerical settings").defaults_to("{}");
    s.section("output", output_section(), "output settings").defaults_to("{}");
    s.cross_check(check_interactions);
    s.cross_check(check_granules_and_walls);
    s.cross_check(check_thermal);
    s.cross_check(check_heat);
    s.cross_check(check_feed);
    s.cross_check([](const ResolvedCase& c, const std::string&) {
      if (c.has_section("shear_bed") && (!c.has("granules.material") || !c.has("gravity")))
        c.fail("shear_bed", "a shear bed needs the `granules` section and `gravity`");
    });
    return s;
  }();
  return schema;
}

}  // namespace gt::config
