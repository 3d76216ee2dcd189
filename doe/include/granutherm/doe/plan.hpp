// SPDX-License-Identifier: MIT
// A design-of-experiments plan (PLAN.yaml, `granutherm doe`): the base case, the design, the factors
// and what to fit. Read with the case-file machinery (declarative schema, units, located errors);
// the reference is docs/doe-plan-reference.md (`granutherm schema --plan --markdown`).
//
// Factors are the seed study's seven (by letter or name, with the seed's ranges as defaults) or any case
// key ({name, key, low, high, unit}). A design point (coded x, -1 ... 1) becomes physical values
// X = center + x half_range, and those become `--set`-style overrides of the base case:
//   A screw_speed           Pi_N = N D sqrt(rho/G), N in rev/s  -> screw.speed = 60 Pi_N/(D sqrt(rho/G)) rpm
//                           with the point's D and the granule material's rho and G
//   B channel_depth_ratio   h/D                                 -> screw.channel_depth = (h/D) D
//   C granule_diameter      D_p                                 -> granules.diameter
//   D granule_length_ratio  L_p/D_p (cylinder shapes only)      -> granules.length_ratio
//   E back_pressure         p                                   -> outlet.back_pressure
//   F external_friction     mu_st                               -> sliding_friction of the pairs of the
//   granule
//                                                                  material with the screw and barrel
//                                                                  materials
//   G screw_diameter        D                                   -> screw.diameter; geometrically similar
//   channel
//                           (lead, flight width, h/D unless B) and hopper (opening, length after it, groove
//                           length and lead) scale with D; clearance and edge radii stay (set by the
//                           granules)
// Replicated points (the same coded point more than once, e.g. centre points) get numerics.seed + r so that
// their spread estimates the scatter of the DEM (same seed, same answer).
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/config/schema.hpp"
#include "granutherm/doe/designs.hpp"
#include "granutherm/doe/fit.hpp"

namespace gt::doe {

enum class DesignKind {
  full_factorial,
  fractional_factorial,
  central_composite,
  box_behnken,
  latin_hypercube
};
const char* to_string(DesignKind k);

enum class FactorKind {
  screw_speed,
  channel_depth_ratio,
  granule_diameter,
  granule_length_ratio,
  back_pressure,
  external_friction,
  screw_diameter,
  generic,
};

/// The seed study's factors (seed paper, DoE table; docs/physics/seed-parameters.md#parameter-table).
struct SeedFactor {
  FactorKind kind;
  const char* letter;  ///< "A" ... "G"
  const char* name;    ///< plan name, e.g. "screw_speed"
  const char* label;   ///< for tables and plots, e.g. "screw speed Pi_N"
  double low, high;    ///< seed range, in `unit`
  const char* unit;    ///< "" (dimensionless), "mm", "bar"
  const char* sets;    ///< the case keys it sets
};
const std::vector<SeedFactor>& seed_factors();

struct Factor {
  FactorKind kind = FactorKind::generic;
  std::string symbol;              ///< "A": terms are named by symbols ("A*B", "A^2")
  std::string name;                ///< "screw_speed", or the generic factor's name
  std::string label;               ///< for tables and plots
  std::string key;                 ///< generic: the case key; seed factors: the keys they set (description)
  double low = 0.0, high = 0.0;    ///< in `unit`
  std::string unit;                ///< "" for dimensionless
  double unit_si = 1.0;            ///< SI value of 1 `unit`
  std::vector<std::string> walls;  ///< F: "barrel", "screw"
  double center() const { return 0.5 * (low + high); }
  double half_range() const { return 0.5 * (high - low); }
  /// X = center + x half_range (exactly low and high at -1 and +1).
  double physical(double coded) const {
    return coded == -1.0 ? low : coded == 1.0 ? high : center() + coded * half_range();
  }
};

struct DesignSpec {
  DesignKind kind = DesignKind::full_factorial;
  int levels = 2;
  int fraction = 0;  ///< p of 2^(k-p)
  std::vector<std::string> generators;
  double axial_distance = 1.0;
  int center_points = 1;
  int points = 0;  ///< Latin hypercube
  std::uint64_t seed = 1;
  bool centered = false;
  int candidates = 10;
};

struct FitSpec {
  std::string primary = "specific_drive_power_J_per_g";
  std::vector<std::string> responses{"drive_power_W"};  ///< besides the primary
  Model model = Model::quadratic;
  bool backward_elimination = false;
  double alpha = 0.05;
};

struct Plan {
  std::string file;  ///< the plan file as given
  std::string name, description;
  std::filesystem::path base_case;         ///< resolved against the plan's folder
  std::vector<config::Override> base_set;  ///< plan.set: applied to the base case before the factors
  bool warm_start = false;                 ///< plan.warm_start (docs/doe.md#warm-starts)
  DesignSpec design;
  std::vector<Factor> factors;
  FitSpec fit;
  std::string yaml;           ///< the resolved plan
  config::ResolvedCase plan;  ///< for located errors (plan.fail(path, ...))
  std::vector<std::string> symbols() const;
  std::vector<std::string> all_responses() const;  ///< primary first
};

/// The PLAN.yaml schema (built once).
const config::Schema& plan_schema();

/// Reads and validates a plan; `base_case_override` replaces plan.base_case (the same plan on another case).
/// Throws gt::ConfigError located in the plan file.
Plan load_plan(const std::string& path, const std::string& base_case_override = {});

/// The plan's coded design: the design's points, then the centre points.
struct CodedDesign {
  std::vector<Point> points;
  std::vector<std::string> generators;  ///< as used ("G = ABCDEF"); empty for a full design
  int resolution = 0;                   ///< two-level fractional part; 0 where not applicable
  double axial_distance = 0.0;          ///< central composite
  std::string description;              ///< "face-centred central composite, 2^3 cube + 6 axial + 3 centre"
};
CodedDesign build_design(const Plan& plan);

/// The overrides that turn the base case into one design point's case (physical values per factor, in the
/// factors' units). `replicate` > 0 shifts numerics.seed. Throws ConfigError located in the plan where a
/// factor does not apply to the base case.
std::vector<config::Override> point_overrides(const Plan& plan, const config::ResolvedCase& base,
                                              const std::vector<double>& physical, int replicate,
                                              const std::string& case_name);

/// The case schema's key at a full path ("materials.PA6.density", "interactions[1].sliding_friction"),
/// or nullptr.
const config::Key* find_case_key(const std::string& path);

}  // namespace gt::doe
