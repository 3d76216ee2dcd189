// SPDX-License-Identifier: MIT
// PLAN.yaml: schema, reading and checks, the coded design, and the factor -> case-key mapping
// (plan.hpp states the mapping; docs/doe.md explains it).
#include "granutherm/doe/plan.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "granutherm/common/error.hpp"
#include "granutherm/common/units.hpp"
#include "granutherm/config/case_schema.hpp"

namespace gt::doe {

namespace u = gt::units;
using config::closed;
using config::open;
using config::positive;
using config::Range;
using config::Schema;

const char* to_string(DesignKind k) {
  switch (k) {
    case DesignKind::full_factorial:
      return "full_factorial";
    case DesignKind::fractional_factorial:
      return "fractional_factorial";
    case DesignKind::central_composite:
      return "central_composite";
    case DesignKind::box_behnken:
      return "box_behnken";
    case DesignKind::latin_hypercube:
      return "latin_hypercube";
  }
  return "";
}

const std::vector<SeedFactor>& seed_factors() {
  // Seed paper, DoE parameter table: Pi_N 1.04e-4 ... 4.43e-4 (150-640 rpm at 30 mm, 75-320 rpm at 60 mm),
  // h/D 0.15-0.2, D_p 2-4 mm, L_p/D_p 1-2, p 36-164 bar, external COF 0.1-0.4, D 30-60 mm.
  static const std::vector<SeedFactor> f = {
      {FactorKind::screw_speed, "A", "screw_speed", "screw speed Pi_N", 1.04e-4, 4.43e-4, "",
       "screw.speed (from Pi_N = N D sqrt(rho/G))"},
      {FactorKind::channel_depth_ratio, "B", "channel_depth_ratio", "channel depth h/D", 0.15, 0.2, "",
       "screw.channel_depth"},
      {FactorKind::granule_diameter, "C", "granule_diameter", "granule diameter", 2.0, 4.0, "mm",
       "granules.diameter"},
      {FactorKind::granule_length_ratio, "D", "granule_length_ratio", "granule L/D", 1.0, 2.0, "",
       "granules.length_ratio"},
      {FactorKind::back_pressure, "E", "back_pressure", "back pressure", 36.0, 164.0, "bar",
       "outlet.back_pressure"},
      {FactorKind::external_friction, "F", "external_friction", "external friction", 0.1, 0.4, "",
       "interactions[granule-screw, granule-barrel].sliding_friction"},
      {FactorKind::screw_diameter, "G", "screw_diameter", "screw diameter", 30.0, 60.0, "mm",
       "screw.diameter, lead, flight_width, channel_depth; barrel lengths"},
  };
  return f;
}

std::vector<std::string> Plan::symbols() const {
  std::vector<std::string> s;
  for (const auto& f : factors) s.push_back(f.symbol);
  return s;
}

std::vector<std::string> Plan::all_responses() const {
  std::vector<std::string> r{fit.primary};
  for (const auto& x : fit.responses)
    if (std::find(r.begin(), r.end(), x) == r.end()) r.push_back(x);
  return r;
}

namespace {

std::shared_ptr<Schema> plan_section() {
  auto s = std::make_shared<Schema>("What this plan is and which case it varies.");
  s->string("name", "short name of the plan; the points' cases are named <name>_<point>");
  s->string("description", "what the plan studies and its expected cost").optional();
  s->string(
      "base_case",
      "the case every point starts from (path relative to this plan file); the factors override its keys");
  s->string_list(
       "set",
       "overrides of the base case for every point, as for --set: [\"output.frame_interval=20 ms\", "
       "\"granules.shape=cylinder\"] (reduced resolution, a granule shape the factors need)")
      .optional();
  s->boolean("warm_start",
             "feed-section plans: a point starts from the state of the nearest finished point that differs "
             "from it in operating-point keys only (--start-from, docs/restart.md#warm-start); replicates "
             "after the first start afresh, so that the pure error is not shrunk by a shared start")
      .defaults_to("false");
  return s;
}

std::shared_ptr<Schema> design_section() {
  auto s = std::make_shared<Schema>(
      "The design in coded factors (-1 = low, 0 = centre, +1 = high): docs/doe.md lists the points of each.");
  s->choice(
      "kind",
      {"full_factorial", "fractional_factorial", "central_composite", "box_behnken", "latin_hypercube"},
      "full_factorial: levels^k points; fractional_factorial: 2^(k-p); central_composite: two-level cube "
      "(or its fraction) + 2k axial points; box_behnken: k = 3..7; latin_hypercube: `points` points");
  s->integer("levels", closed(2, 9), "full_factorial: levels per factor (3 or more for a quadratic model)")
      .defaults_to("2");
  s->integer("fraction", closed(1, 10),
             "fractional_factorial (required), central_composite (optional): p of the 2^(k-p) cube")
      .optional();
  s->string_list("generators",
                 "generated factors of the fraction, e.g. [\"G = ABCDEF\"] (factor symbols); default: the "
                 "standard maximum-resolution generators")
      .optional();
  s->number("axial_distance", Range{0.0, 10.0, true, false},
            "central_composite: axial points at +-alpha (1: face-centred, every point inside the ranges)")
      .defaults_to("1");
  s->integer("center_points", closed(0, 1000), "centre points added to the design (replicates get new seeds)")
      .defaults_to("1");
  s->integer("points", closed(2, 100000), "latin_hypercube (required): number of points").optional();
  s->integer("seed", closed(0, 4294967295.0), "latin_hypercube: random seed").defaults_to("1");
  s->boolean("centered", "latin_hypercube: points at the stratum centres instead of random within")
      .defaults_to("false");
  s->integer("candidates", closed(1, 10000),
             "latin_hypercube: random candidates drawn; the one with the largest smallest distance is kept")
      .defaults_to("10");
  return s;
}

std::vector<std::string> factor_choices() {
  std::vector<std::string> c;
  for (const auto& f : seed_factors()) c.push_back(f.letter);
  for (const auto& f : seed_factors()) c.push_back(f.name);
  return c;
}

std::shared_ptr<Schema> factor_entry() {
  auto s = std::make_shared<Schema>(
      "One factor: a seed-study factor (`factor`, by letter or name; low/high default to the seed range) or "
      "any case key (`name`, `key`, `low`, `high`, `unit`).");
  s->choice("factor", factor_choices(),
            "a seed factor: A screw_speed (Pi_N), B channel_depth_ratio (h/D), C granule_diameter (mm), D "
            "granule_length_ratio (L/D), E back_pressure (bar), F external_friction, G screw_diameter (mm)")
      .optional();
  s->string("name", "generic factor: its name (tables, plots)").optional();
  s->string("key", "generic factor: the case key it sets, as for --set (e.g. shear_bed.sliding_speed)")
      .optional();
  s->string(
       "symbol",
       "one capital letter naming the factor in the model terms; seed factors: their letter; default: the "
       "first letter not taken")
      .optional();
  s->number("low", Range{}, "low level (coded -1), in `unit`").optional();
  s->number("high", Range{}, "high level (coded +1), in `unit`").optional();
  s->string("unit",
            "unit of low and high: generic factors on a dimensional key (required there); seed factors C, E, "
            "G (default mm, bar, mm)")
      .optional();
  s->string_list("walls", "F: the walls whose pair with the granules it sets, [screw, barrel] (default both)")
      .optional();
  return s;
}

std::shared_ptr<Schema> fit_section() {
  auto s = std::make_shared<Schema>(
      "The response-surface fit: which summary.json numbers, which model (docs/doe.md).");
  s->string(
       "primary",
       "summary.json key of the primary response (written to fit.json); dotted paths reach nested numbers "
       "(power_by_partner_W.barrel)")
      .defaults_to("specific_drive_power_J_per_g");
  s->string_list("responses",
                 "further summary.json keys, each fitted to fit_<key>.json; absent: [drive_power_W]")
      .optional();
  s->choice("model", {"linear", "interaction", "quadratic"},
            "linear: main effects; interaction: + two-factor interactions; quadratic: + squares")
      .defaults_to("quadratic");
  s->boolean("backward_elimination",
             "remove insignificant terms one at a time (largest p first, hierarchy kept)")
      .defaults_to("false");
  s->number("alpha", open(0.0, 1.0), "backward elimination: keep terms with p <= alpha").defaults_to("0.05");
  return s;
}

}  // namespace

const Schema& plan_schema() {
  static const Schema schema = [] {
    Schema s(
        "A design-of-experiments plan for `granutherm doe PLAN.yaml -o OUT`: a base case, a design over "
        "coded "
        "factors, and the responses to fit. Factor levels are plain numbers in the factor's unit.");
    s.section("plan", plan_section(), "name, description, base case");
    s.section("design", design_section(), "the experimental design");
    s.list("factors", factor_entry(), "the factors, in model order (seed factors and generic case keys)");
    s.section("fit", fit_section(), "responses and regression model").defaults_to("{}");
    return s;
  }();
  return schema;
}

const config::Key* find_case_key(const std::string& path) {
  const Schema* s = &config::case_schema();
  const config::Key* key = nullptr;
  std::vector<std::string> segs;
  size_t start = 0;
  while (start <= path.size()) {
    const size_t dot = path.find('.', start);
    segs.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (size_t i = 0; i < segs.size(); ++i) {
    if (!s) return nullptr;
    std::string name = segs[i];
    bool indexed = false;
    if (const size_t br = name.find('['); br != std::string::npos) {
      if (name.back() != ']') return nullptr;
      name = name.substr(0, br);
      indexed = true;
    }
    key = s->find(name);
    if (!key) return nullptr;
    switch (key->kind) {
      case config::Kind::kList:
        if (!indexed) return nullptr;
        s = key->sub.get();
        break;
      case config::Kind::kMap:
        if (indexed || ++i >= segs.size()) return nullptr;  // the entry's name
        s = key->sub.get();
        break;
      case config::Kind::kSection:
        if (indexed) return nullptr;
        s = key->sub.get();
        break;
      default:
        if (indexed || i + 1 != segs.size()) return nullptr;
        return key;
    }
  }
  return nullptr;  // a section, not a value
}

namespace {

const SeedFactor& seed_factor(const std::string& letter_or_name) {
  for (const auto& f : seed_factors())
    if (letter_or_name == f.letter || letter_or_name == f.name) return f;
  throw std::logic_error("unknown seed factor " + letter_or_name);
}

double unit_scale(const config::ResolvedCase& c, const std::string& path, const std::string& unit,
                  u::Dimension dim) {
  try {
    const u::Quantity q = u::parse("1 " + unit);
    if (!(q.dim == dim))
      c.fail(path, fmt::format("unit '{}' has dimension {}, expected {}", unit, u::to_string(q.dim),
                               u::si_unit_name(dim)));
    return q.value_si;
  } catch (const u::UnitError& e) {
    c.fail(path, std::string("not a unit: ") + e.what());
  }
}

Factor read_factor(const config::ResolvedCase& c, size_t i) {
  const std::string p = fmt::format("factors[{}]", i);
  Factor f;
  const bool seed = c.has(p + ".factor");
  if (seed) {
    for (const std::string k : {"key", "name"})
      if (c.has(p + "." + k))
        c.fail(p + "." + k, "a seed factor (`factor`) sets its own keys; give `factor` or `name` + `key`");
    const SeedFactor& s = seed_factor(c.text(p + ".factor"));
    f.kind = s.kind;
    f.symbol = s.letter;
    f.name = s.name;
    f.label = s.label;
    f.key = s.sets;
    f.low = c.has(p + ".low") ? c.si(p + ".low") : s.low;
    f.high = c.has(p + ".high") ? c.si(p + ".high") : s.high;
    f.unit = s.unit;
    if (c.has(p + ".unit")) {
      if (f.unit.empty())
        c.fail(p + ".unit", fmt::format("factor {} ({}) is dimensionless", s.letter, s.name));
      if (!c.has(p + ".low") || !c.has(p + ".high"))
        c.fail(p + ".unit", "a unit other than the default needs `low` and `high` in it");
      f.unit = c.text(p + ".unit");
    }
    if (!f.unit.empty())
      f.unit_si =
          unit_scale(c, p + ".unit", f.unit, f.kind == FactorKind::back_pressure ? u::kPressure : u::kLength);
    if (c.has(p + ".symbol") && c.text(p + ".symbol") != f.symbol)
      c.fail(p + ".symbol", fmt::format("seed factor {} keeps its letter", s.name));
    if (c.has(p + ".walls")) {
      if (f.kind != FactorKind::external_friction) c.fail(p + ".walls", "only factor F has `walls`");
      f.walls = c.words(p + ".walls");
      for (const auto& w : f.walls)
        if (w != "screw" && w != "barrel") c.fail(p + ".walls", "walls are `screw` and `barrel`");
      if (f.walls.empty()) c.fail(p + ".walls", "at least one wall");
    } else if (f.kind == FactorKind::external_friction) {
      f.walls = {"screw", "barrel"};
    }
    if (f.kind == FactorKind::external_friction) {
      std::vector<std::string> pairs;
      for (const auto& w : f.walls) pairs.push_back("granule-" + w);
      f.key = fmt::format("interactions[{}].sliding_friction", fmt::join(pairs, ", "));
    }
  } else {
    for (const std::string k : {"name", "key", "low", "high"})
      if (!c.has(p + "." + k))
        c.fail(p,
               "a factor is either `factor: A..G` (a seed factor) or a generic factor with `name`, `key`, "
               "`low`, `high` (and `unit` for a dimensional key); missing `" +
                   k + "`");
    if (c.has(p + ".walls")) c.fail(p + ".walls", "only factor F has `walls`");
    f.kind = FactorKind::generic;
    f.name = c.text(p + ".name");
    f.label = f.name;
    f.key = c.text(p + ".key");
    f.low = c.si(p + ".low");
    f.high = c.si(p + ".high");
    const config::Key* key = find_case_key(f.key);
    if (!key)
      c.fail(p + ".key",
             fmt::format("'{}' is not a key of the case schema (docs/case-reference.md); list items "
                         "by index, e.g. interactions[1].sliding_friction",
                         f.key));
    if (key->kind == config::Kind::kQuantity) {
      if (!c.has(p + ".unit"))
        c.fail(p, fmt::format("'{}' is a quantity: give `unit` (e.g. {})", f.key,
                              key->display_unit.empty() ? u::si_unit_name(key->dim) : key->display_unit));
      f.unit = c.text(p + ".unit");
      if (key->absolute_temperature) {
        if (f.unit != "degC" && f.unit != "K") c.fail(p + ".unit", "a temperature factor is in degC or K");
      } else {
        f.unit_si = unit_scale(c, p + ".unit", f.unit, key->dim);
      }
    } else if (key->kind == config::Kind::kNumber) {
      if (c.has(p + ".unit")) c.fail(p + ".unit", fmt::format("'{}' is a plain number: no unit", f.key));
    } else {
      c.fail(p + ".key", "a factor varies a quantity or a plain number (not a whole number, word or list)");
    }
    if (c.has(p + ".symbol")) f.symbol = c.text(p + ".symbol");
  }
  if (!(f.high > f.low)) c.fail(p + ".high", fmt::format("high must be greater than low ({:g})", f.low));
  if (f.kind == FactorKind::screw_speed && !(f.low > 0.0)) c.fail(p + ".low", "Pi_N must be > 0");
  if ((f.kind == FactorKind::channel_depth_ratio) && !(f.low > 0.0 && f.high < 0.5))
    c.fail(p, "h/D must lie in 0 < h/D < 0.5");
  if ((f.kind == FactorKind::granule_diameter || f.kind == FactorKind::screw_diameter ||
       f.kind == FactorKind::granule_length_ratio || f.kind == FactorKind::back_pressure) &&
      !(f.low > 0.0))
    c.fail(p + ".low", "must be > 0");
  if (f.kind == FactorKind::external_friction && !(f.low >= 0.0)) c.fail(p + ".low", "must be >= 0");
  return f;
}

}  // namespace

Plan load_plan(const std::string& path, const std::string& base_case_override) {
  Plan plan;
  plan.plan = config::load_case(path, plan_schema());
  const config::ResolvedCase& c = plan.plan;
  plan.file = path;
  plan.yaml = c.yaml();
  plan.name = c.text("plan.name");
  if (c.has("plan.description")) plan.description = c.text("plan.description");
  if (!base_case_override.empty()) {
    plan.base_case = base_case_override;
  } else {
    plan.base_case = std::filesystem::path(c.text("plan.base_case"));
    if (plan.base_case.is_relative())
      plan.base_case = std::filesystem::path(path).parent_path() / plan.base_case;
  }
  plan.warm_start = c.boolean("plan.warm_start");
  if (c.has("plan.set"))
    for (const auto& arg : c.words("plan.set")) {
      try {
        plan.base_set.push_back(config::parse_override(arg));
      } catch (const ConfigError&) {
        c.fail("plan.set", fmt::format("'{}' is not key.path=value", arg));
      }
    }
  for (char ch : plan.name)
    if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' || ch == '.'))
      c.fail("plan.name", "letters, digits, '_', '-' and '.' only (it names files)");

  // Design.
  DesignSpec& d = plan.design;
  const std::string kind = c.text("design.kind");
  for (DesignKind k : {DesignKind::full_factorial, DesignKind::fractional_factorial,
                       DesignKind::central_composite, DesignKind::box_behnken, DesignKind::latin_hypercube})
    if (kind == to_string(k)) d.kind = k;
  d.levels = static_cast<int>(c.integer("design.levels"));
  if (c.has("design.fraction")) d.fraction = static_cast<int>(c.integer("design.fraction"));
  if (c.has("design.generators")) d.generators = c.words("design.generators");
  d.axial_distance = c.si("design.axial_distance");
  d.center_points = static_cast<int>(c.integer("design.center_points"));
  if (c.has("design.points")) d.points = static_cast<int>(c.integer("design.points"));
  d.seed = static_cast<std::uint64_t>(c.integer("design.seed"));
  d.centered = c.boolean("design.centered");
  d.candidates = static_cast<int>(c.integer("design.candidates"));
  if (d.kind == DesignKind::fractional_factorial && !c.has("design.fraction") && d.generators.empty())
    c.fail("design", "fractional_factorial needs `fraction` (p of 2^(k-p)) or `generators`");
  if (d.kind == DesignKind::latin_hypercube && !c.has("design.points"))
    c.fail("design", "latin_hypercube needs `points`");
  if (!d.generators.empty() && d.kind != DesignKind::fractional_factorial &&
      d.kind != DesignKind::central_composite)
    c.fail("design.generators", "only fractional_factorial and central_composite designs have generators");
  if (c.has("design.fraction") && d.kind != DesignKind::fractional_factorial &&
      d.kind != DesignKind::central_composite)
    c.fail("design.fraction", "only fractional_factorial and central_composite designs have a fraction");

  // Factors: seed factors keep their letters; the others take the first free letter.
  const size_t n = c.size("factors");
  if (n == 0) c.fail("factors", "at least one factor");
  for (size_t i = 0; i < n; ++i) plan.factors.push_back(read_factor(c, i));
  std::set<std::string> taken, names, keys;
  for (size_t i = 0; i < n; ++i) {
    const Factor& f = plan.factors[i];
    const std::string p = fmt::format("factors[{}]", i);
    if (!names.insert(f.name).second) c.fail(p, fmt::format("factor '{}' is given twice", f.name));
    if (f.kind == FactorKind::generic && !keys.insert(f.key).second)
      c.fail(p + ".key", fmt::format("two factors set '{}'", f.key));
    if (!f.symbol.empty()) {
      if (f.symbol.size() != 1 || !std::isupper(static_cast<unsigned char>(f.symbol[0])))
        c.fail(p + ".symbol", "one capital letter, A to Z");
      if (!taken.insert(f.symbol).second)
        c.fail(p + ".symbol", fmt::format("symbol {} is taken by another factor", f.symbol));
    }
  }
  for (auto& f : plan.factors) {
    if (!f.symbol.empty()) continue;
    for (char ch = 'A'; ch <= 'Z'; ++ch)
      if (!taken.count(std::string(1, ch))) {
        f.symbol = std::string(1, ch);
        taken.insert(f.symbol);
        break;
      }
    if (f.symbol.empty()) c.fail("factors", "more than 26 factors");
  }
  // A generic factor must not set what a seed factor sets.
  const std::map<FactorKind, std::vector<std::string>> seed_keys = {
      {FactorKind::screw_speed, {"screw.speed"}},
      {FactorKind::channel_depth_ratio, {"screw.channel_depth"}},
      {FactorKind::granule_diameter, {"granules.diameter"}},
      {FactorKind::granule_length_ratio, {"granules.length_ratio"}},
      {FactorKind::back_pressure, {"outlet.back_pressure"}},
      {FactorKind::screw_diameter,
       {"screw.diameter", "screw.lead", "screw.flight_width", "screw.channel_depth",
        "barrel.hopper_opening_length", "barrel.length_after_hopper", "heat.barrel.outer_diameter",
        "heat.barrel.cooling.pitch_diameter", "heat.barrel.cooling.bore_diameter",
        "heat.barrel.cooling.width"}},
  };
  for (size_t i = 0; i < n; ++i) {
    if (plan.factors[i].kind != FactorKind::generic) continue;
    for (const auto& f : plan.factors)
      if (auto it = seed_keys.find(f.kind); it != seed_keys.end())
        for (const auto& k : it->second)
          if (plan.factors[i].key == k)
            c.fail(fmt::format("factors[{}].key", i),
                   fmt::format("'{}' is already set by seed factor {} ({})", k, f.symbol, f.name));
  }

  // Fit.
  plan.fit.primary = c.text("fit.primary");
  plan.fit.responses =
      c.has("fit.responses") ? c.words("fit.responses") : std::vector<std::string>{"drive_power_W"};
  const std::string model = c.text("fit.model");
  plan.fit.model = model == "linear"        ? Model::linear
                   : model == "interaction" ? Model::interaction
                                            : Model::quadratic;
  plan.fit.backward_elimination = c.boolean("fit.backward_elimination");
  plan.fit.alpha = c.si("fit.alpha");
  (void)build_design(plan);  // design errors are input errors: report them now
  return plan;
}

CodedDesign build_design(const Plan& plan) {
  const config::ResolvedCase& c = plan.plan;
  const DesignSpec& d = plan.design;
  const int k = static_cast<int>(plan.factors.size());
  const std::vector<std::string> symbols = plan.symbols();
  CodedDesign out;
  try {
    std::vector<Generator> gens;
    const bool fractional =
        d.kind == DesignKind::fractional_factorial ||
        (d.kind == DesignKind::central_composite && (d.fraction > 0 || !d.generators.empty()));
    if (fractional) {
      if (!d.generators.empty()) {
        for (const auto& g : d.generators) gens.push_back(parse_generator(g, symbols));
        if (d.fraction > 0 && static_cast<int>(gens.size()) != d.fraction)
          c.fail("design.generators", fmt::format("fraction {} needs {} generators", d.fraction, d.fraction));
      } else {
        gens = standard_generators(k, d.fraction);
      }
      for (const auto& g : gens) out.generators.push_back(format_generator(g, symbols));
      out.resolution = resolution(k, gens);
    }
    switch (d.kind) {
      case DesignKind::full_factorial:
        out.points = full_factorial(k, d.levels);
        out.description = fmt::format("full factorial, {} levels, {}^{} = {} points", d.levels, d.levels, k,
                                      out.points.size());
        break;
      case DesignKind::fractional_factorial:
        out.points = fractional_factorial(k, gens);
        out.description = fmt::format("fractional factorial 2^({}-{}) = {} points, resolution {}", k,
                                      gens.size(), out.points.size(), out.resolution);
        break;
      case DesignKind::central_composite: {
        out.points = central_composite(k, d.axial_distance, gens);
        out.axial_distance = d.axial_distance;
        const size_t cube = out.points.size() - 2 * static_cast<size_t>(k);
        out.description = fmt::format(
            "{}central composite (alpha = {:g}), {} cube{} + {} axial points",
            d.axial_distance == 1.0 ? "face-centred " : "", d.axial_distance, cube,
            gens.empty() ? "" : fmt::format(" (2^({}-{}), resolution {})", k, gens.size(), out.resolution),
            2 * k);
        break;
      }
      case DesignKind::box_behnken:
        out.points = box_behnken(k);
        out.description = fmt::format("Box-Behnken, {} points", out.points.size());
        break;
      case DesignKind::latin_hypercube:
        out.points = latin_hypercube(k, d.points, d.seed, d.centered, d.candidates);
        out.description = fmt::format("Latin hypercube, {} points (seed {}, best of {} by maximin)", d.points,
                                      d.seed, d.candidates);
        break;
    }
  } catch (const std::invalid_argument& e) {
    c.fail("design", e.what());
  }
  add_center_points(out.points, k, d.center_points);
  if (d.center_points > 0) out.description += fmt::format(" + {} centre", d.center_points);
  return out;
}

namespace {

std::string num(double v) {
  return fmt::format("{:.12g}", v);
}
std::string qty(double si, double scale, const std::string& unit) {
  return fmt::format("{:.12g} {}", si / scale, unit);
}

// The interaction index of the pair [a, b] (either order), or -1.
int pair_index(const config::ResolvedCase& c, const std::string& a, const std::string& b) {
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const auto& pair = c.words(fmt::format("interactions[{}].between", i));
    if (pair.size() == 2 && ((pair[0] == a && pair[1] == b) || (pair[0] == b && pair[1] == a)))
      return static_cast<int>(i);
  }
  return -1;
}

}  // namespace

std::vector<config::Override> point_overrides(const Plan& plan, const config::ResolvedCase& base,
                                              const std::vector<double>& physical, int replicate,
                                              const std::string& case_name) {
  const config::ResolvedCase& c = plan.plan;
  std::vector<config::Override> o;
  o.push_back({"case.name", case_name});
  auto factor_path = [&](size_t i) { return fmt::format("factors[{}]", i); };
  auto need = [&](size_t i, const std::string& section, const std::string& what) {
    if (!base.has_section(section))
      c.fail(factor_path(i), fmt::format("factor {} ({}) needs a base case with `{}` ({}); {} has none",
                                         plan.factors[i].symbol, plan.factors[i].name, section, what,
                                         plan.base_case.string()));
  };
  // Geometry first: the point's screw diameter feeds A and B.
  double D = base.has("screw.diameter") ? base.si("screw.diameter") : 0.0;
  double h_over_D = base.has("screw.channel_depth") && D > 0 ? base.si("screw.channel_depth") / D : 0.0;
  bool set_depth = false;
  for (size_t i = 0; i < plan.factors.size(); ++i) {
    const Factor& f = plan.factors[i];
    if (f.kind == FactorKind::screw_diameter) {
      need(i, "screw", "a feed-section case");
      D = physical[i] * f.unit_si;
      set_depth = true;
    }
    if (f.kind == FactorKind::channel_depth_ratio) {
      need(i, "screw", "a feed-section case");
      h_over_D = physical[i];
      set_depth = true;
    }
  }
  for (size_t i = 0; i < plan.factors.size(); ++i) {
    const Factor& f = plan.factors[i];
    const double X = physical[i];
    switch (f.kind) {
      case FactorKind::screw_speed: {
        need(i, "screw", "a feed-section case");
        const std::string g = "materials." + base.text("granules.material");
        const double root = std::sqrt(base.si(g + ".density") / base.si(g + ".shear_modulus"));
        const double rev_s = X / (D * root);
        o.push_back({"screw.speed", num(60.0 * rev_s) + " rpm"});
        break;
      }
      case FactorKind::channel_depth_ratio:
        break;  // with the geometry below
      case FactorKind::granule_diameter:
        need(i, "granules", "granules");
        o.push_back({"granules.diameter", qty(X * f.unit_si, 1e-3, "mm")});
        break;
      case FactorKind::granule_length_ratio: {
        need(i, "granules", "granules");
        const std::string& shape = base.text("granules.shape");
        if (shape != "cylinder" && shape != "elliptical_cylinder")
          c.fail(factor_path(i),
                 fmt::format("factor D (L/D) needs cylinder granules; the base case's shape is {}", shape));
        o.push_back({"granules.length_ratio", num(X)});
        break;
      }
      case FactorKind::back_pressure:
        need(i, "outlet", "a feed-section case");
        o.push_back({"outlet.back_pressure", qty(X * f.unit_si, 1e5, "bar")});
        break;
      case FactorKind::external_friction: {
        need(i, "screw", "a feed-section case");
        const std::string& g = base.text("granules.material");
        std::set<int> done;
        for (const auto& w : f.walls) {
          const int idx = pair_index(base, g, base.text(w + ".material"));
          if (idx < 0)
            c.fail(factor_path(i),
                   fmt::format("the base case has no pair [{}, {}]", g, base.text(w + ".material")));
          if (done.insert(idx).second)
            o.push_back({fmt::format("interactions[{}].sliding_friction", idx), num(X)});
        }
        break;
      }
      case FactorKind::screw_diameter: {
        const double D0 = base.si("screw.diameter"), s = D / D0;
        o.push_back({"screw.diameter", qty(D, 1e-3, "mm")});
        for (const std::string k :
             {"screw.lead", "screw.flight_width", "barrel.hopper_opening_length",
              "barrel.length_after_hopper", "barrel.grooves.length", "barrel.grooves.lead"})
          if (base.has(k)) o.push_back({k, qty(base.si(k) * s, 1e-3, "mm")});
        // the barrel's thermal model and its sensors stay geometrically similar too (a 60 mm screw in the
        // 30 mm stand's feed bush would put the cooling bores inside the bore); the mesh size stays
        for (const std::string k : {"heat.barrel.outer_diameter", "heat.barrel.cooling.pitch_diameter",
                                    "heat.barrel.cooling.bore_diameter", "heat.barrel.cooling.width"})
          if (base.has(k)) o.push_back({k, qty(base.si(k) * s, 1e-3, "mm")});
        if (base.has_section("heat"))
          for (size_t t = 0; t < base.size("heat.thermocouples"); ++t)
            for (const char* q : {".z", ".depth"}) {
              const std::string k = fmt::format("heat.thermocouples[{}]{}", t, q);
              o.push_back({k, qty(base.si(k) * s, 1e-3, "mm")});
            }
        break;
      }
      case FactorKind::generic: {
        const config::Key* key = find_case_key(f.key);
        o.push_back({f.key, key->kind == config::Kind::kNumber ? num(X) : num(X) + " " + f.unit});
        break;
      }
    }
  }
  if (set_depth) o.push_back({"screw.channel_depth", qty(h_over_D * D, 1e-3, "mm")});
  if (replicate > 0)
    o.push_back({"numerics.seed", std::to_string(base.integer("numerics.seed") + replicate)});
  return o;
}

}  // namespace gt::doe
