// SPDX-License-Identifier: MIT
// Unit parsing with UDUNITS-2: its system database (udunits2.xml) reads the unit expression, and a thin
// layer of granutherm's own on top (see units.hpp for the rules):
//
//  - Angle as a dimension. UDUNITS treats the radian as dimensionless for convertibility, but it keeps it
//    in a unit's structure as a "dimensionless basic unit": rad/s is s^-1 rad, rpm is 2*pi/60 s^-1 rad,
//    Hz is s^-1. We read every unit's structure with a ut_visitor (scale and the powers of the basic
//    units m, kg, s, K and rad) into our own Dimension, so rpm and rad/s stay angular velocities and Hz a
//    frequency. The only bridge is the screw-speed rule of parse_as (a reciprocal time counts
//    revolutions: 150 1/min = 150 rpm). Units of other base dimensions (A, mol, cd) are refused.
//  - Conversion is value_si = number * scale, with scale the unit's SI factor as UDUNITS builds it
//    (prefixes and definitions multiplied out once, when the unit is parsed). The hand-written parser did
//    the same multiplication (number * product of table factors), so every unit whose factor UDUNITS
//    builds to the same double converts bit for bit as before; tests/data/units_reference.txt checks
//    this for every shipped case. One factor differs (the litre, see amend_database()); it is redefined.
//  - A few symbols the hand-written table knew and UDUNITS lacks or reads otherwise are added
//    (deg, rev, Wh; C is degree Celsius, not coulomb).
//
// UDUNITS' parser keeps global state, so all calls into it are serialised by one mutex; parsed units are
// cached by their text.
#include "granutherm/common/units.hpp"

#include <udunits2.h>

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <mutex>
#include <numbers>
#include <optional>
#include <string>
#include <vector>

namespace gt::units {

namespace {

constexpr double kPi = std::numbers::pi;

std::string trim(std::string_view s) {
  size_t a = 0, b = s.size();
  while (a < b && std::isspace(static_cast<unsigned char>(s[a]))) ++a;
  while (b > a && std::isspace(static_cast<unsigned char>(s[b - 1]))) --b;
  return std::string(s.substr(a, b - a));
}

struct UnitFree {
  void operator()(ut_unit* u) const { ut_free(u); }
};
using UnitPtr = std::unique_ptr<ut_unit, UnitFree>;

/// A unit expression in SI: value_si = number * scale; a bare temperature is absolute as
/// T_K = number * scale + offset_k.
struct UnitInfo {
  double scale = 1.0;
  Dimension dim{};
  bool bare_temperature = false;
  double offset_k = 0.0;
};

constexpr const char* kKnownUnits =
    "units are UDUNITS-2's, e.g. mm in ft, g kg lb, s min h, degC K degF, deg rpm, Pa bar MPa psi, W kW hp, "
    "%, "
    "combined with ' ', '*', '/', '^' and parentheses";

class UnitSystem {
 public:
  static UnitSystem& instance() {
    static UnitSystem system;  // loaded once; thread-safe initialisation
    return system;
  }

  UnitInfo lookup(const std::string& unit) {
    std::lock_guard lock(mutex_);
    if (!system_) throw UnitError(load_error_);
    if (auto it = cache_.find(unit); it != cache_.end()) return it->second;
    UnitInfo info = read(unit);
    cache_.emplace(unit, info);
    return info;
  }

  ~UnitSystem() {
    base_.clear();
    if (system_) ut_free_system(system_);
  }
  UnitSystem(const UnitSystem&) = delete;
  UnitSystem& operator=(const UnitSystem&) = delete;

 private:
  UnitSystem() {
    ut_set_error_message_handler(ut_ignore);  // UDUNITS would print its errors to stderr
    system_ = ut_read_xml(nullptr);
    if (!system_) {
      load_error_ = "cannot load the UDUNITS-2 unit database " + database_path() +
                    ": install libudunits2-data (scripts/setup) or point UDUNITS2_XML_PATH at udunits2.xml";
      return;
    }
    bool ok = true;
    for (const char* name : {"meter", "kilogram", "second", "kelvin", "radian"}) {
      base_.emplace_back(ut_get_unit_by_name(system_, name));
      ok &= base_.back() != nullptr;
    }
    if (!ok || !amend_database()) {
      load_error_ = "the UDUNITS-2 unit database " + database_path() +
                    " lacks units granutherm builds on (meter, kilogram, second, kelvin, radian, arc_degree, "
                    "revolution, watt, hour, degree_Celsius)";
      base_.clear();
      ut_free_system(system_);
      system_ = nullptr;
    }
  }

  static std::string database_path() {
    ut_status where = UT_SUCCESS;
    const char* path = ut_get_path_xml(nullptr, &where);
    return std::string(path ? path : "(no path)") +
           (where == UT_OPEN_ENV ? " (named by UDUNITS2_XML_PATH)" : " (the installed default)");
  }

  UnitPtr named(const char* name) const { return UnitPtr(ut_get_unit_by_name(system_, name)); }

  // Map `symbol` (or `name`) to `unit`, replacing what the database maps it to, if anything.
  bool define_symbol(const char* symbol, const ut_unit* unit) {
    ut_unmap_symbol_to_unit(system_, symbol, UT_ASCII);
    ut_unmap_symbol_to_unit(system_, symbol, UT_UTF8);
    return unit && ut_map_symbol_to_unit(symbol, UT_UTF8, unit) == UT_SUCCESS;
  }
  bool define_name(const char* name, const ut_unit* unit) {
    ut_unmap_name_to_unit(system_, name, UT_ASCII);
    ut_unmap_name_to_unit(system_, name, UT_UTF8);
    return unit && ut_map_name_to_unit(name, UT_UTF8, unit) == UT_SUCCESS;
  }

  // granutherm's amendments to the database (symbols of the hand-written table, bitwise as it had them).
  // False where the database lacks a unit they build on.
  bool amend_database() {
    bool ok = true;
    // deg (the table's symbol of the arc degree; UDUNITS knows degree, arcdeg and the degree sign) and rev
    // (revolution); UDUNITS' factors pi/180 and 2*pi are the table's to the bit.
    ok &= define_symbol("deg", named("arc_degree").get());
    ok &= define_symbol("rev", named("revolution").get());
    // Wh, and with the prefixes kWh, MWh (3600 J, exact).
    const UnitPtr watt = named("watt"), hour = named("hour");
    const UnitPtr watt_hour(watt && hour ? ut_multiply(watt.get(), hour.get()) : nullptr);
    ok &= define_symbol("Wh", watt_hour.get());
    // C: the table read it as degree Celsius (granutherm has no charges; UDUNITS: coulomb).
    ok &= define_symbol("C", named("degree_Celsius").get());
    // The litre: UDUNITS defines it as dm^3 = (0.1 m)^3, which rounds to 1e-3 + 1 ulp; the table (and the
    // shipped "5 L", e.g. the water bath's default volume) had exactly 1e-3 m^3. Redefined as 1e-3 m^3,
    // so that mL = 1e-3 * 1e-3 = 1e-6 m^3 exactly as well.
    const UnitPtr cubic_meter(ut_raise(base_[0].get(), 3));
    const UnitPtr litre(cubic_meter ? ut_scale(1e-3, cubic_meter.get()) : nullptr);
    for (const char* s : {"L", "l"}) ok &= define_symbol(s, litre.get());
    for (const char* n : {"liter", "litre", "liters", "litres"}) ok &= define_name(n, litre.get());
    return ok;
  }

  struct Walk {
    const UnitSystem* self = nullptr;
    double scale = 1.0;
    Dimension dim{};
    std::string problem;  // empty: a plain (scaled) product of granutherm's base units
  };

  static ut_status visit_basic(const ut_unit* u, void* arg) {
    return add_power(u, 1, *static_cast<Walk*>(arg));
  }
  static ut_status visit_product(const ut_unit*, int count, const ut_unit* const* basic, const int* powers,
                                 void* arg) {
    for (int i = 0; i < count; ++i)
      if (add_power(basic[i], powers[i], *static_cast<Walk*>(arg)) != UT_SUCCESS) return UT_VISIT_ERROR;
    return UT_SUCCESS;
  }
  static ut_status visit_galilean(const ut_unit*, double scale, const ut_unit* underlying, double,
                                  void* arg) {
    // The offset (degC, degF) is read by a converter in read(); the scale is the unit's SI factor.
    static_cast<Walk*>(arg)->scale *= scale;
    return ut_accept_visitor(underlying, &kVisitor, arg);
  }
  static ut_status visit_timestamp(const ut_unit*, const ut_unit*, double, void* arg) {
    static_cast<Walk*>(arg)->problem = "is a time stamp, not a unit";
    return UT_VISIT_ERROR;
  }
  static ut_status visit_logarithmic(const ut_unit*, double, const ut_unit*, void* arg) {
    static_cast<Walk*>(arg)->problem = "is logarithmic (no SI factor)";
    return UT_VISIT_ERROR;
  }
  static ut_status add_power(const ut_unit* u, int power, Walk& w) {
    for (size_t i = 0; i < w.self->base_.size(); ++i) {
      if (ut_compare(u, w.self->base_[i].get()) == 0) {
        w.dim.exp[i] += power;
        return UT_SUCCESS;
      }
    }
    char name[64] = "?";
    ut_format(u, name, sizeof name, UT_ASCII | UT_NAMES);
    w.problem = std::string("has a dimension granutherm does not use (") + name +
                "; only length, mass, time, temperature and angle)";
    return UT_VISIT_ERROR;
  }
  static constexpr ut_visitor kVisitor{visit_basic, visit_product, visit_galilean, visit_timestamp,
                                       visit_logarithmic};

  UnitInfo read(const std::string& unit) const {
    // UDUNITS ignores a stray ')' ("mm)" reads as mm): check the parentheses first.
    int depth = 0;
    for (char c : unit) {
      depth += c == '(' ? 1 : c == ')' ? -1 : 0;
      if (depth < 0) throw UnitError("unexpected ')' in unit '" + unit + "'");
    }
    if (depth > 0) throw UnitError("missing ')' in unit '" + unit + "'");
    UnitPtr u(ut_parse(system_, unit.c_str(), UT_UTF8));
    if (!u) {
      if (const std::optional<std::string> bad = unknown_word(unit))
        throw UnitError("unknown unit '" + *bad + "' (" + kKnownUnits + ")");
      throw UnitError("cannot read the unit '" + unit + "' (" + kKnownUnits + ")");
    }
    Walk w;
    w.self = this;
    if (ut_accept_visitor(u.get(), &kVisitor, &w) != UT_SUCCESS || !w.problem.empty())
      throw UnitError("the unit '" + unit + "' " + (w.problem.empty() ? "cannot be read" : w.problem));
    UnitInfo info{w.scale, w.dim, false, 0.0};
    if (info.dim == kTemperature) {
      // A bare temperature: its origin in kelvin from UDUNITS' converter (degC: 273.15, degF: 255.37...).
      info.bare_temperature = true;
      cv_converter* to_kelvin = ut_get_converter(u.get(), base_[3].get());
      if (!to_kelvin) throw UnitError("the unit '" + unit + "' cannot be converted to kelvin");
      info.offset_k = cv_convert_double(to_kelvin, 0.0);
      cv_free(to_kelvin);
    }
    return info;
  }

  // The first word of `unit` that is no unit on its own (for the message), if any.
  std::optional<std::string> unknown_word(const std::string& unit) const {
    size_t i = 0;
    while (i < unit.size()) {
      auto separator = [&](size_t k) {
        const unsigned char c = static_cast<unsigned char>(unit[k]);
        return c == ' ' || c == '*' || c == '/' || c == '(' || c == ')' || c == '^' || c == '.' || c == '-' ||
               c == '+' || std::isdigit(c) || unit.compare(k, 2, "·") == 0;
      };
      while (i < unit.size() && separator(i)) ++i;
      size_t j = i;
      while (j < unit.size() && !separator(j)) ++j;
      if (j > i) {
        const std::string word = unit.substr(i, j - i);
        if (!UnitPtr(ut_parse(system_, word.c_str(), UT_UTF8))) return word;
      }
      i = j;
    }
    return std::nullopt;
  }

  ut_system* system_ = nullptr;
  std::string load_error_;
  std::vector<UnitPtr> base_;  // m, kg, s, K, rad: the order of Dimension::exp
  std::mutex mutex_;
  std::map<std::string, UnitInfo> cache_;
};

struct Parsed {
  double number = 0.0;
  std::string unit;  // trimmed; empty for a plain number
  UnitInfo info;
};

Parsed parse_parts(std::string_view text) {
  Written w = split_written(text);
  Parsed p;
  p.number = w.number;
  p.unit = std::move(w.unit);
  if (!p.unit.empty()) p.info = UnitSystem::instance().lookup(p.unit);
  return p;
}

Quantity quantity_of(const Parsed& p) {
  Quantity q;
  if (p.unit.empty()) {
    q.value_si = p.number;
    q.dim = kDimensionless;
    return q;
  }
  q.value_si = p.number * p.info.scale;
  q.dim = p.info.dim;
  q.bare_temperature = p.info.bare_temperature;
  q.offset_k = p.info.offset_k;
  return q;
}

// "1/min", "1 / s", "min^-1", "min-1": a reciprocal time as written, the extruder's screw speed n.
bool reciprocal_time(const std::string& unit) {
  auto is_time = [](const std::string& t) {
    if (t.empty()) return false;
    try {
      return UnitSystem::instance().lookup(t).dim == kTime;
    } catch (const UnitError&) {
      return false;
    }
  };
  if (unit.size() > 1 && unit[0] == '1') {
    const std::string rest = trim(std::string_view(unit).substr(1));
    if (!rest.empty() && rest[0] == '/') return is_time(trim(std::string_view(rest).substr(1)));
  }
  for (std::string_view suffix : {"^-1", "-1"})
    if (unit.size() > suffix.size() && unit.compare(unit.size() - suffix.size(), suffix.size(), suffix) == 0)
      return is_time(trim(std::string_view(unit).substr(0, unit.size() - suffix.size())));
  return false;
}

}  // namespace

Dimension operator*(Dimension a, Dimension b) {
  for (size_t i = 0; i < a.exp.size(); ++i) a.exp[i] += b.exp[i];
  return a;
}
Dimension operator/(Dimension a, Dimension b) {
  for (size_t i = 0; i < a.exp.size(); ++i) a.exp[i] -= b.exp[i];
  return a;
}

Written split_written(std::string_view text) {
  const std::string s = trim(text);
  if (s.empty()) throw UnitError("empty value; expected '<number> <unit>'");
  // The number: strtod accepts forms like 1e-3, .5, -2; reject inf/nan spelled out.
  const char* begin = s.c_str();
  char* end = nullptr;
  const double number = std::strtod(begin, &end);
  if (end == begin) throw UnitError("expected a number first, as in '3 mm'");
  if (!std::isfinite(number)) throw UnitError("the number is not finite");
  return Written{number, trim(std::string_view(s).substr(static_cast<size_t>(end - begin)))};
}

Quantity parse(std::string_view text) {
  return quantity_of(parse_parts(text));
}

double parse_as(std::string_view text, Dimension expected, bool absolute) {
  const Parsed p = parse_parts(text);
  const Quantity q = quantity_of(p);
  if (!(q.dim == expected)) {
    // The screw-speed rule: a reciprocal time for a rotational speed counts revolutions (n = 150 1/min is
    // 150 rev/min = 150 * 2*pi/60 rad/s, bit for bit as 150 rpm). Hz stays a frequency.
    if (expected == kAngularVelocity && q.dim == kFrequency && reciprocal_time(p.unit))
      return p.number * (p.info.scale * (2.0 * kPi));
    if (q.dim == kDimensionless && expected != kDimensionless)
      throw UnitError("a unit is required: expected a quantity in " + si_unit_name(expected));
    std::string hint;
    if (expected == kAngularVelocity && q.dim == kFrequency)
      hint = "; a screw speed as a frequency is written as a reciprocal time, e.g. 150 1/min (= 150 rpm)";
    throw UnitError("wrong unit: has dimension " + si_unit_name(q.dim) + ", expected " +
                    si_unit_name(expected) + hint);
  }
  if (expected == kTemperature && absolute) {
    if (!q.bare_temperature) throw UnitError("an absolute temperature needs the unit degC, K or degF");
    const double t = q.value_si + q.offset_k;
    if (t < 0.0) throw UnitError("below absolute zero");
    return t;
  }
  return q.value_si;
}

std::string to_string(Dimension d) {
  static const char* names[] = {"m", "kg", "s", "K", "rad"};
  std::string out;
  for (size_t i = 0; i < d.exp.size(); ++i) {
    if (d.exp[i] == 0) continue;
    if (!out.empty()) out += ' ';
    out += names[i];
    if (d.exp[i] != 1) out += "^" + std::to_string(d.exp[i]);
  }
  return out.empty() ? "dimensionless" : out;
}

std::string si_unit_name(Dimension d) {
  struct Named {
    Dimension d;
    const char* name;
  };
  static const Named named[] = {
      {kLength, "m (length)"},
      {kArea, "m^2 (area)"},
      {kVolume, "m^3 (volume)"},
      {kMass, "kg (mass)"},
      {kTime, "s (time)"},
      {kTemperature, "K or degC (temperature)"},
      {kAngle, "rad or deg (angle)"},
      {kAngularVelocity, "rpm or rad/s (rotational speed)"},
      {kVelocity, "m/s (velocity)"},
      {kAcceleration, "m/s^2 (acceleration)"},
      {kDensity, "kg/m^3 (density)"},
      {kForce, "N (force)"},
      {kPressure, "Pa or bar (pressure)"},
      {kEnergy, "J (energy) or N m (torque)"},
      {kPower, "W (power)"},
      {kFrequency, "1/s or Hz (frequency)"},
      {kMassFlow, "kg/s or kg/h (mass flow)"},
      {kSpecificHeat, "J/(kg K) (specific heat)"},
      {kThermalConductivity, "W/(m K) (thermal conductivity)"},
      {kHeatTransferCoeff, "W/(m^2 K) (heat-transfer coefficient)"},
      {kHeatCapacity, "J/K (heat capacity)"},
      {kThermalConductance, "W/K (thermal conductance)"},
      {kStiffness, "N/m (stiffness)"},
      {kSpecificEnergy, "J/kg (specific energy)"},
      {kDimensionless, "a plain number (dimensionless)"},
  };
  for (const auto& n : named)
    if (n.d == d) return n.name;
  return to_string(d);
}

}  // namespace gt::units
