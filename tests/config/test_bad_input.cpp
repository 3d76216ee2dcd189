// SPDX-License-Identifier: MIT
// Generated bad input: every key of the case, plan and measured-data schemas (walked, never listed), set in
// a shipped file that has the key's section, with a missing, unknown or other-dimension unit, NaN, inf,
// garbage, a list for a scalar, a negative value where the range is non-negative, and each documented
// bound and the next value beyond it. Every bad variant must be a ConfigError naming the key; every
// documented bound must pass the range check. In-process (load_case with --set overrides): fast.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <numbers>
#include <optional>
#include <set>
#include <sstream>

#include <fmt/format.h>

#include "granutherm/config/case.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/config/measured_schema.hpp"
#include "granutherm/doe/plan.hpp"

namespace fs = std::filesystem;
using namespace gt::config;

namespace {

const fs::path kSrc = GT_SOURCE_DIR;

// One key of a schema at a concrete path of a base file ("materials.PA6.density" in quickstart.yaml).
struct Target {
  std::string pattern;  // "materials.<name>.density"
  std::string path;
  const Key* key = nullptr;
  std::string base;  // the file's text
  std::string file;
};

struct Base {
  std::string file, text;
  ResolvedCase resolved;
};

std::string read_text(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Walks the schema and the base's resolved structure together; the first base that reaches a key keeps it.
void walk(const Schema& s, const Base& b, const std::string& pattern, const std::string& path,
          std::map<std::string, Target>& out) {
  for (const Key& k : s.keys()) {
    const std::string kp = path.empty() ? k.name : path + "." + k.name;
    const std::string pp = pattern.empty() ? k.name : pattern + "." + k.name;
    if (k.kind == Kind::kSection) {
      if (b.resolved.has_section(kp)) walk(*k.sub, b, pp, kp, out);
      out.emplace(pp, Target{pp, kp, &k, b.text, b.file});  // the section itself: a scalar for it
    } else if (k.kind == Kind::kMap) {
      const auto names = b.resolved.names(kp);
      if (!names.empty()) walk(*k.sub, b, pp + ".<name>", kp + "." + names.front(), out);
    } else if (k.kind == Kind::kList) {
      if (b.resolved.size(kp) > 0) walk(*k.sub, b, pp + "[i]", kp + "[0]", out);
    } else {
      out.emplace(pp, Target{pp, kp, &k, b.text, b.file});
    }
  }
}

// Every key pattern of the schema, reachable or not.
void patterns(const Schema& s, const std::string& prefix, std::set<std::string>& out) {
  for (const Key& k : s.keys()) {
    const std::string p = prefix.empty() ? k.name : prefix + "." + k.name;
    if (k.kind == Kind::kMap) patterns(*k.sub, p + ".<name>", out);
    if (k.kind == Kind::kList) patterns(*k.sub, p + "[i]", out);
    if (k.kind == Kind::kSection) patterns(*k.sub, p, out);
    if (k.kind != Kind::kMap && k.kind != Kind::kList) out.insert(p);
  }
}

std::map<std::string, Target> targets(const Schema& schema, const std::vector<fs::path>& files) {
  std::map<std::string, Target> out;
  for (const auto& f : files) {
    Base b{f.string(), read_text(f), {}};
    b.resolved = load_case_text(b.text, b.file, schema);
    walk(schema, b, "", "", out);
  }
  return out;
}

std::vector<fs::path> yaml_files_with(const std::vector<fs::path>& dirs, const std::string& top_key) {
  std::vector<fs::path> files;
  for (const auto& d : dirs)
    for (const auto& e : fs::directory_iterator(kSrc / d))
      if (e.path().extension() == ".yaml") {
        const auto keys = top_level_keys(e.path().string());
        if (std::find(keys.begin(), keys.end(), top_key) != keys.end()) files.push_back(e.path());
      }
  std::sort(files.begin(), files.end());
  return files;
}

// The variants of one key that must be refused (value texts for --set).
std::vector<std::string> bad_values(const Key& k) {
  const std::string u = k.absolute_temperature ? "degC" : k.display_unit;
  const std::string other = k.dim == gt::units::kMass ? "1 m" : "1 kg";
  std::vector<std::string> v;
  switch (k.kind) {
    case Kind::kQuantity:
      v = {"1", "1 flurbs", other, "nan " + u, "inf " + u, "1e999 " + u, "garbage", "[1 " + u + "]"};
      if (k.range.min >= 0.0) v.push_back(k.absolute_temperature ? "-1 K" : "-1 " + u);
      if (k.absolute_temperature) v.push_back("-300 degC");  // below absolute zero
      break;
    case Kind::kNumber:
      v = {other, "nan", "inf", "garbage", "[1]"};
      if (k.range.min >= 0.0) v.push_back("-1");
      break;
    case Kind::kInteger:
      v = {"1.5", "garbage", "nan", "[1]"};
      if (k.range.min >= 0.0) v.push_back("-1");
      break;
    case Kind::kQuantityList:
      v = {"1 " + u, "[" + other + "]", "[nan " + u + "]", "[garbage]"};
      break;
    case Kind::kNumberList:
      v = {"1", "[" + other + "]", "[nan]", "[garbage]"};
      break;
    case Kind::kBoolean:
      v = {"maybe", "[true]"};
      break;
    case Kind::kChoice:
      v = {"no_such_choice", "[" + k.choices.front() + "]"};
      break;
    case Kind::kString:
    case Kind::kSection:
      v = {"[a, b]"};
      if (k.kind == Kind::kSection) v.push_back("3");
      break;
    case Kind::kStringList:
      v = {"{a: b}"};
      break;
    default:
      break;
  }
  return v;
}

// A documented bound as written in the docs, and the next value beyond it in the documented unit.
struct BoundCase {
  std::string at, beyond;
  bool open;
};
std::vector<BoundCase> bound_values(const Key& k) {
  std::vector<BoundCase> out;
  const std::string unit = documented_unit(k);
  const double scale = documented_scale(k);
  auto text = [&](double x) { return fmt::format("{:.17g}{}", x, unit.empty() ? "" : " " + unit); };
  auto add = [&](double bound_si, bool open, double outward) {
    if (!std::isfinite(bound_si)) return;
    const double b = Range::documented(bound_si, scale);
    const double next = k.kind == Kind::kInteger ? b + outward : std::nextafter(b, outward * HUGE_VAL);
    out.push_back({text(b), text(next), open});
  };
  if (k.kind != Kind::kQuantity && k.kind != Kind::kNumber && k.kind != Kind::kInteger) return out;
  add(k.range.min, k.range.min_open, -1.0);
  add(k.range.max, k.range.max_open, +1.0);
  return out;
}

// Loads the target's base with path=value; returns the error, if any.
std::optional<gt::ConfigError> load_with(const Schema& schema, const Target& t, const std::string& value) {
  try {
    load_case_text(t.base, t.file, schema, {Override{t.path, value}});
  } catch (const gt::ConfigError& e) {
    return e;
  }
  return std::nullopt;
}

bool names_key(const gt::ConfigError& e, const std::string& path) {
  return (e.key() == path || e.key().rfind(path + "[", 0) == 0) &&
         std::string(e.what()).find(path) != std::string::npos;
}

void expect_refused(const Schema& schema, const Target& t, const std::string& value, const char* what) {
  const auto e = load_with(schema, t, value);
  if (!e) {
    ADD_FAILURE() << t.path << " = '" << value << "' (" << what << ") accepted, in " << t.file;
    return;
  }
  EXPECT_TRUE(names_key(*e, t.path)) << t.path << " = '" << value << "' (" << what << "): " << e->what();
}

// Each documented bound passes the range check (a cross-check may still refuse the case: then the error is
// not "out of range" of this key); the next value beyond a closed bound, and an open bound itself, do not.
void check_bounds(const Schema& schema, const Target& t, int& n_bounds) {
  for (const BoundCase& b : bound_values(*t.key)) {
    ++n_bounds;
    const auto at = load_with(schema, t, b.at);
    const bool range_refused =
        at && at->key() == t.path && std::string(at->what()).find("out of range") != std::string::npos;
    if (b.open) {
      EXPECT_TRUE(range_refused) << t.path << " = '" << b.at
                                 << "' is an open bound: " << (at ? at->what() : "");
    } else {
      EXPECT_FALSE(range_refused) << t.path << " = '" << b.at << "' is a documented bound: " << at->what();
      expect_refused(schema, t, b.beyond, "beyond the documented bound");
    }
  }
}

struct Coverage {
  int keys = 0, variants = 0, bounds = 0;
};

Coverage run_schema(const Schema& schema, const std::vector<fs::path>& files) {
  const auto ts = targets(schema, files);
  std::set<std::string> all;
  patterns(schema, "", all);
  for (const auto& p : all)
    EXPECT_TRUE(ts.count(p)) << "no shipped file has the section of '" << p
                             << "': add one (tests/data/input_bases) so that the key is tested";
  Coverage cov;
  for (const auto& [pattern, t] : ts) {
    ++cov.keys;
    for (const auto& v : bad_values(*t.key)) {
      expect_refused(schema, t, v, "bad value");
      ++cov.variants;
    }
    check_bounds(schema, t, cov.bounds);
  }
  return cov;
}

}  // namespace

TEST(GeneratedBadInput, EveryCaseKey) {
  const auto files =
      yaml_files_with({"cases", "validation/blockflow", "validation/bridge", "validation/outlet_plate",
                       "validation/pellet_shape", "tests/data/cases", "tests/data/input_bases"},
                      "case");
  ASSERT_GE(files.size(), 10u);
  const Coverage cov = run_schema(case_schema(), files);
  EXPECT_GE(cov.keys, 150);
  EXPECT_GE(cov.bounds, 20);
  std::cout << cov.keys << " keys, " << cov.variants << " bad variants, " << cov.bounds << " bounds\n";
}

TEST(GeneratedBadInput, EveryPlanKey) {
  const Coverage cov =
      run_schema(gt::doe::plan_schema(), yaml_files_with({"cases", "tests/data/doe"}, "plan"));
  EXPECT_GE(cov.keys, 20);
}

TEST(GeneratedBadInput, EveryMeasuredKey) {
  const Coverage cov =
      run_schema(measured_schema(), yaml_files_with({"cases", "tests/data/input_bases"}, "measurement"));
  EXPECT_GE(cov.keys, 20);
}

// The bound that was refused (issue 18): 180 deg is the documented maximum of the opening angle.
TEST(GeneratedBadInput, DocumentedAngleBoundIsAcceptedExactly) {
  const std::string qs = (kSrc / "cases/quickstart.yaml").string();
  EXPECT_NO_THROW(load_case(qs, case_schema(), {parse_override("barrel.hopper_opening_angle=180 deg")}));
  EXPECT_NO_THROW(
      load_case(qs, case_schema(), {parse_override("barrel.hopper_opening_angle=3.141592653589793 rad")}));
  const ResolvedCase c =
      load_case(qs, case_schema(), {parse_override("barrel.hopper_opening_angle=180 deg")});
  EXPECT_LE(c.si("barrel.hopper_opening_angle"), std::numbers::pi);
  EXPECT_THROW(
      load_case(qs, case_schema(), {parse_override("barrel.hopper_opening_angle=180.00000000000003 deg")}),
      gt::ConfigError);
  EXPECT_THROW(load_case(qs, case_schema(), {parse_override("barrel.hopper_opening_angle=3.1416 rad")}),
               gt::ConfigError);
}
