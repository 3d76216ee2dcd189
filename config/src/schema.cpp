// SPDX-License-Identifier: MIT
#include "granutherm/config/schema.hpp"

#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>

#include <fmt/format.h>

namespace gt::config {

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  if (min_open ? !(v > min) : !(v >= min)) return false;
  if (max_open ? !(v < max) : !(v <= max)) return false;
  return true;
}

namespace {
// Within kConversionUlps of a finite bound (0 has no rounding to forgive).
bool meets(double v, double bound) {
  if (!std::isfinite(bound) || bound == 0.0) return v == bound;
  const double ulp =
      std::nextafter(std::abs(bound), std::numeric_limits<double>::infinity()) - std::abs(bound);
  return std::abs(v - bound) <= Range::kConversionUlps * ulp;
}
}  // namespace

bool Range::contains_converted(double v) const {
  if (std::isnan(v)) return false;
  if (meets(v, min)) return !min_open;
  if (meets(v, max)) return !max_open;
  return contains(v);
}

double Range::documented(double bound_si, double display_scale) {
  if (!std::isfinite(bound_si) || display_scale == 1.0) return bound_si;
  return std::strtod(fmt::format("{:.15g}", bound_si / display_scale).c_str(), nullptr);
}

bool Range::contains_documented(double number, double display_scale) const {
  return Range{documented(min, display_scale), documented(max, display_scale), min_open, max_open}.contains(
      number);
}

std::string Range::describe(double scale, const std::string& unit) const {
  const bool has_min = std::isfinite(min), has_max = std::isfinite(max);
  const std::string u = unit.empty() ? "" : " " + unit;
  auto num = [&](double v) { return fmt::format("{:.15g}", documented(v, scale)); };
  if (has_min && has_max)
    return fmt::format("{} {} x {} {}{}", num(min), min_open ? "<" : "<=", max_open ? "<" : "<=", num(max),
                       u);
  if (has_min) return fmt::format("{} {}{}", min_open ? ">" : ">=", num(min), u);
  if (has_max) return fmt::format("{} {}{}", max_open ? "<" : "<=", num(max), u);
  return "any value";
}

std::string documented_unit(const Key& k) {
  if (k.kind != Kind::kQuantity && k.kind != Kind::kQuantityList) return "";
  return k.absolute_temperature ? "K" : k.display_unit;
}

double documented_scale(const Key& k) {
  const std::string unit = documented_unit(k);
  if (unit.empty() || k.absolute_temperature) return 1.0;
  try {
    return units::parse("1 " + unit).value_si;
  } catch (const units::UnitError&) {
    return 1.0;
  }
}

std::string describe_range(const Key& k) {
  return k.range.describe(documented_scale(k), documented_unit(k));
}

std::optional<double> accept_in_range(const Key& k, std::string_view text, double v_si) {
  bool inside = false;
  try {
    const units::Written w = units::split_written(text);
    inside = w.unit == documented_unit(k) ? k.range.contains_documented(w.number, documented_scale(k))
                                          : k.range.contains_converted(v_si);
  } catch (const units::UnitError&) {
    inside = k.range.contains_converted(v_si);
  }
  if (!inside || std::isnan(v_si)) return std::nullopt;
  if (!k.range.min_open && v_si < k.range.min) return k.range.min;
  if (!k.range.max_open && v_si > k.range.max) return k.range.max;
  return v_si;
}

Schema& Schema::add(Key k) {
  keys_.push_back(std::move(k));
  return *this;
}

Schema& Schema::quantity(std::string name, units::Dimension dim, Range r, std::string display_unit,
                         std::string doc) {
  add(Key{.name = std::move(name),
          .kind = Kind::kQuantity,
          .dim = dim,
          .range = r,
          .display_unit = std::move(display_unit),
          .doc = std::move(doc)});
  return *this;
}
Schema& Schema::temperature(std::string name, std::string doc) {
  add(Key{.name = std::move(name),
          .kind = Kind::kQuantity,
          .dim = units::kTemperature,
          .absolute_temperature = true,
          .range = positive(),
          .display_unit = "degC",
          .doc = std::move(doc)});
  return *this;
}
Schema& Schema::number(std::string name, Range r, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kNumber, .range = r, .doc = std::move(doc)});
  return *this;
}
Schema& Schema::integer(std::string name, Range r, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kInteger, .range = r, .doc = std::move(doc)});
  return *this;
}
Schema& Schema::boolean(std::string name, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kBoolean, .doc = std::move(doc)});
  return *this;
}
Schema& Schema::string(std::string name, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kString, .doc = std::move(doc)});
  return *this;
}
Schema& Schema::choice(std::string name, std::vector<std::string> choices, std::string doc) {
  add(Key{
      .name = std::move(name), .kind = Kind::kChoice, .choices = std::move(choices), .doc = std::move(doc)});
  return *this;
}
Schema& Schema::section(std::string name, std::shared_ptr<const Schema> sub, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kSection, .doc = std::move(doc), .sub = std::move(sub)});
  return *this;
}
Schema& Schema::map(std::string name, std::shared_ptr<const Schema> entry, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kMap, .doc = std::move(doc), .sub = std::move(entry)});
  return *this;
}
Schema& Schema::list(std::string name, std::shared_ptr<const Schema> item, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kList, .doc = std::move(doc), .sub = std::move(item)});
  return *this;
}
Schema& Schema::number_list(std::string name, Range r, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kNumberList, .range = r, .doc = std::move(doc)});
  return *this;
}
Schema& Schema::quantity_list(std::string name, units::Dimension dim, Range r, std::string display_unit,
                              std::string doc) {
  quantity(std::move(name), dim, r, std::move(display_unit), std::move(doc));
  keys_.back().kind = Kind::kQuantityList;
  return *this;
}
Schema& Schema::temperature_list(std::string name, std::string doc) {
  temperature(std::move(name), std::move(doc));
  keys_.back().kind = Kind::kQuantityList;
  return *this;
}
Schema& Schema::string_list(std::string name, std::string doc) {
  add(Key{.name = std::move(name), .kind = Kind::kStringList, .doc = std::move(doc)});
  return *this;
}

Schema& Schema::optional() {
  keys_.back().required = false;
  return *this;
}
Schema& Schema::defaults_to(std::string text) {
  keys_.back().required = false;
  keys_.back().default_text = std::move(text);
  return *this;
}

const Key* Schema::find(const std::string& name) const {
  for (const auto& k : keys_)
    if (k.name == name) return &k;
  return nullptr;
}

namespace {

std::string kind_text(const Key& k) {
  switch (k.kind) {
    case Kind::kQuantity:
      return k.absolute_temperature ? "temperature (degC or K)"
                                    : "quantity [" + units::si_unit_name(k.dim) + "]";
    case Kind::kNumber:
      return "number";
    case Kind::kInteger:
      return "integer";
    case Kind::kBoolean:
      return "true/false";
    case Kind::kString:
      return "text";
    case Kind::kChoice: {
      std::string s = "one of:";
      for (const auto& c : k.choices) s += " `" + c + "`";
      return s;
    }
    case Kind::kSection:
      return "section";
    case Kind::kMap:
      return "named entries";
    case Kind::kList:
      return "list";
    case Kind::kNumberList:
      return "list of numbers";
    case Kind::kQuantityList:
      return "list of quantities [" + units::si_unit_name(k.dim) + "]";
    case Kind::kStringList:
      return "list of names";
  }
  return "";
}

void markdown_section(std::ostringstream& os, const Schema& s, const std::string& path, int depth) {
  if (!s.keys().empty()) {
    os << "| key | kind | required / default | allowed | meaning |\n|---|---|---|---|---|\n";
    for (const auto& k : s.keys()) {
      std::string allowed;
      if (k.kind == Kind::kQuantity || k.kind == Kind::kNumber || k.kind == Kind::kInteger ||
          k.kind == Kind::kNumberList || k.kind == Kind::kQuantityList) {
        allowed = describe_range(k);
      }
      std::string req =
          k.required ? "required" : (k.default_text ? "default `" + *k.default_text + "`" : "optional");
      os << "| `" << path << k.name << "` | " << kind_text(k) << " | " << req << " | " << allowed << " | "
         << k.doc << " |\n";
    }
    os << "\n";
  }
  for (const auto& k : s.keys()) {
    if (!k.sub) continue;
    std::string sub_path = path + k.name +
                           (k.kind == Kind::kMap    ? ".<name>."
                            : k.kind == Kind::kList ? "[i]."
                                                    : ".");
    os << std::string(static_cast<size_t>(depth + 2), '#') << " `" << path << k.name << "`\n\n";
    if (!k.sub->doc().empty()) os << k.sub->doc() << "\n\n";
    markdown_section(os, *k.sub, sub_path, depth + 1);
  }
}

}  // namespace

std::string schema_markdown(const Schema& root, const std::string& title) {
  std::ostringstream os;
  os << "# " << title << "\n\n";
  if (!root.doc().empty()) os << root.doc() << "\n\n";
  markdown_section(os, root, "", 0);
  return os.str();
}

}  // namespace gt::config
