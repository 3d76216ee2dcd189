// SPDX-License-Identifier: MIT
// Declarative schema of a case file: which keys a section has, their kinds (quantity with a
// dimension, number, integer, boolean, string, choice), allowed ranges, whether they are required,
// and defaults. Defaults exist only for numerics and output keys (never for a physical parameter);
// the reader lists every default it applied.
#pragma once

#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "granutherm/common/units.hpp"

namespace gt::config {

enum class Kind {
  kQuantity,      ///< "<number> <unit>" with a dimension; SI inside
  kNumber,        ///< plain real number (dimensionless), "5 %" allowed
  kInteger,       ///< whole number
  kBoolean,       ///< true/false
  kString,        ///< free text
  kChoice,        ///< one of a fixed list of words
  kSection,       ///< a mapping with fixed keys (its own Schema)
  kMap,           ///< a mapping from user-chosen names to entries of one Schema (e.g. materials)
  kList,          ///< a sequence of entries of one Schema (e.g. interactions)
  kNumberList,    ///< a sequence of plain numbers
  kQuantityList,  ///< a sequence of quantities of one dimension
  kStringList,    ///< a sequence of words (e.g. the two materials of a pair)
};

/// Closed or open interval on the SI value.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
  bool max_open = false;
  bool contains(double v) const;
  /// An SI value converted from a unit the range is not documented in: a bound counts as met within
  /// kConversionUlps of it (the conversion rounds), so "3.141592653589793 rad" meets "<= 180 deg".
  bool contains_converted(double v) const;
  /// A bound as documented: SI / display scale, to 15 significant digits (pi rad -> 180 deg exactly).
  static double documented(double bound_si, double display_scale);
  /// A number written in the display unit, compared exactly with the documented bounds.
  bool contains_documented(double number, double display_scale) const;
  /// "> 0", "0 < x <= 1", "[0, 0.5)" ... in the key's display unit, the bounds as `documented`.
  std::string describe(double display_scale, const std::string& display_unit) const;
  static constexpr int kConversionUlps = 4;
};

inline Range positive() {
  return Range{0.0, std::numeric_limits<double>::infinity(), true, false};
}
inline Range non_negative() {
  return Range{0.0, std::numeric_limits<double>::infinity(), false, false};
}
inline Range closed(double a, double b) {
  return Range{a, b, false, false};
}
inline Range open_closed(double a, double b) {
  return Range{a, b, true, false};
}
inline Range closed_open(double a, double b) {
  return Range{a, b, false, true};
}
inline Range open(double a, double b) {
  return Range{a, b, true, true};
}

class Schema;

struct Key {
  std::string name;
  Kind kind = Kind::kQuantity;
  units::Dimension dim{};
  bool absolute_temperature = false;
  Range range{};
  std::vector<std::string> choices;
  bool required = true;
  std::optional<std::string> default_text;  ///< numerics/output only
  std::string display_unit;                 ///< the unit users write, e.g. "mm" (docs and messages)
  std::string doc;
  std::shared_ptr<const Schema> sub;  ///< for kSection, kMap, kList
  size_t min_items = 0;               ///< for lists
  size_t max_items = std::numeric_limits<size_t>::max();
};

/// The unit a key's range is documented in ("mm"; "K" for absolute temperatures; "" for plain numbers)
/// and its SI value.
std::string documented_unit(const Key& k);
double documented_scale(const Key& k);
/// The key's range in its documented unit, as messages and docs print it.
std::string describe_range(const Key& k);
/// The range check of a value as written (`text`, read as `v_si`): exact against the documented bounds
/// when written in the documented unit, within a few ulps after a conversion. Returns the SI value (moved
/// onto a closed SI bound it met, so that later code sees it inside the range), or nothing if outside.
std::optional<double> accept_in_range(const Key& k, std::string_view text, double v_si);

/// Cross-key check run after a section validated; throws ConfigError through the Reporter.
class ResolvedCase;
using CrossCheck = std::function<void(const ResolvedCase&, const std::string& section_path)>;

/// A section's keys, built fluently: Schema s; s.quantity("density", kDensity, positive(), "kg/m^3", "...");
class Schema {
 public:
  explicit Schema(std::string doc = {}) : doc_(std::move(doc)) {}

  Schema& quantity(std::string name, units::Dimension dim, Range r, std::string display_unit,
                   std::string doc);
  Schema& temperature(std::string name, std::string doc);  ///< absolute temperature ("25 degC")
  Schema& number(std::string name, Range r, std::string doc);
  Schema& integer(std::string name, Range r, std::string doc);
  Schema& boolean(std::string name, std::string doc);
  Schema& string(std::string name, std::string doc);
  Schema& choice(std::string name, std::vector<std::string> choices, std::string doc);
  Schema& section(std::string name, std::shared_ptr<const Schema> sub, std::string doc);
  Schema& map(std::string name, std::shared_ptr<const Schema> entry, std::string doc);
  Schema& list(std::string name, std::shared_ptr<const Schema> item, std::string doc);
  Schema& number_list(std::string name, Range r, std::string doc);
  Schema& quantity_list(std::string name, units::Dimension dim, Range r, std::string display_unit,
                        std::string doc);
  Schema& string_list(std::string name, std::string doc);
  Schema& temperature_list(std::string name, std::string doc);  ///< absolute temperatures

  /// Mark the last key optional, with or without a default (defaults: numerics/output only).
  Schema& optional();
  Schema& defaults_to(std::string text);

  Schema& cross_check(CrossCheck c) {
    checks_.push_back(std::move(c));
    return *this;
  }

  const std::vector<Key>& keys() const { return keys_; }
  const Key* find(const std::string& name) const;
  const std::vector<CrossCheck>& checks() const { return checks_; }
  const std::string& doc() const { return doc_; }

 private:
  Schema& add(Key k);
  std::vector<Key> keys_;
  std::vector<CrossCheck> checks_;
  std::string doc_;
};

/// Markdown reference of a schema (for `granutherm schema --markdown`).
std::string schema_markdown(const Schema& root, const std::string& title);

}  // namespace gt::config
