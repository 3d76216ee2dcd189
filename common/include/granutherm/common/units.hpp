// SPDX-License-Identifier: MIT
// Quantities with units, as case files write them ("3 mm", "0.25 W/(m K)", "150 rpm", "100 bar",
// "25 degC", "2.5 in", "500 psi", "150 lb/h", "68 degF", "15 hp"), converted to SI with a dimension check.
// Unit expressions are read by UDUNITS-2 (its system database); common/src/units.cpp adds granutherm's
// rules on top. Everything inside granutherm is SI; angles are radians and screw speeds rad/s ("rpm" is
// rev/min, one rev = 2*pi rad).
//
// Angle is a dimension of its own (UDUNITS treats the radian as dimensionless): rpm, rev/s, rad/s are
// angular velocities and not frequencies, Hz and 1/s are frequencies. The one bridge, for a rotational-
// speed key only (parse_as with kAngularVelocity): a reciprocal time as written ("1/min", "1/s",
// "min^-1") counts revolutions, the extruder's n = 150 1/min = 150 rpm = 150 * 2*pi/60 rad/s. rad/s
// stays rad/s, Hz is refused there, and a frequency key reads 1/min as 1/60 Hz.
//
// Temperatures: a value whose whole unit is a temperature ("25 degC", "300 K", "68 degF") can be read as
// an absolute temperature (kelvin) or as a temperature difference; inside compound units
// ("W/(m K)", "J/(kg degC)", "Btu/(lb degF)") degC, K and degF are always differences (their scale only).
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>

namespace gt::units {

/// Exponents of the base dimensions: length, mass, time, temperature, angle.
/// Angle is kept as a dimension of its own so that "rpm" and "rad/s" cannot be confused.
struct Dimension {
  std::array<int, 5> exp{0, 0, 0, 0, 0};
  constexpr bool operator==(const Dimension&) const = default;
};

constexpr Dimension make_dim(int m, int kg, int s, int K, int rad = 0) {
  return Dimension{{m, kg, s, K, rad}};
}

inline constexpr Dimension kDimensionless = make_dim(0, 0, 0, 0);
inline constexpr Dimension kLength = make_dim(1, 0, 0, 0);
inline constexpr Dimension kArea = make_dim(2, 0, 0, 0);
inline constexpr Dimension kVolume = make_dim(3, 0, 0, 0);
inline constexpr Dimension kMass = make_dim(0, 1, 0, 0);
inline constexpr Dimension kTime = make_dim(0, 0, 1, 0);
inline constexpr Dimension kTemperature = make_dim(0, 0, 0, 1);
inline constexpr Dimension kAngle = make_dim(0, 0, 0, 0, 1);
inline constexpr Dimension kAngularVelocity = make_dim(0, 0, -1, 0, 1);
inline constexpr Dimension kVelocity = make_dim(1, 0, -1, 0);
inline constexpr Dimension kAcceleration = make_dim(1, 0, -2, 0);
inline constexpr Dimension kDensity = make_dim(-3, 1, 0, 0);
inline constexpr Dimension kForce = make_dim(1, 1, -2, 0);
inline constexpr Dimension kPressure = make_dim(-1, 1, -2, 0);
inline constexpr Dimension kEnergy = make_dim(2, 1, -2, 0);
inline constexpr Dimension kPower = make_dim(2, 1, -3, 0);
inline constexpr Dimension kTorque = kEnergy;
inline constexpr Dimension kFrequency = make_dim(0, 0, -1, 0);
inline constexpr Dimension kMassFlow = make_dim(0, 1, -1, 0);
inline constexpr Dimension kSpecificHeat = make_dim(2, 0, -2, -1);         // J/(kg K)
inline constexpr Dimension kThermalConductivity = make_dim(1, 1, -3, -1);  // W/(m K)
inline constexpr Dimension kHeatTransferCoeff = make_dim(0, 1, -3, -1);    // W/(m^2 K)
inline constexpr Dimension kHeatCapacity = make_dim(2, 1, -2, -1);         // J/K
inline constexpr Dimension kThermalConductance = make_dim(2, 1, -3, -1);   // W/K
inline constexpr Dimension kStiffness = make_dim(0, 1, -2, 0);             // N/m
inline constexpr Dimension kSpecificEnergy = make_dim(2, 0, -2, 0);        // J/kg

/// A parsed value: SI number, its dimension, and whether the unit was a bare temperature
/// (in which case `offset_k` converts it to an absolute temperature: T_K = value_si + offset_k).
struct Quantity {
  double value_si = 0.0;
  Dimension dim{};
  bool bare_temperature = false;
  double offset_k = 0.0;
};

/// Thrown for text that is not "<number> [unit]" or whose unit is unknown; the message says what
/// was wrong. Callers (the case-file reader) turn it into a ConfigError that names file and key.
class UnitError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// Parse "<number> [unit expression]". Unit expressions are UDUNITS-2's: units and prefixes of its
/// database combined with spaces or '*' (product), '/', parentheses and integer powers ("m^2", "m2",
/// "m²", "s^-1"). Throws UnitError for an unknown unit, a syntax error or a dimension outside length,
/// mass, time, temperature and angle (and if the UDUNITS-2 database cannot be loaded).
Quantity parse(std::string_view text);

/// "<number> [unit]" split as written, without looking the unit up: the number (strtod) and the trimmed
/// unit text ("" for a plain number). Throws UnitError as parse does for a missing or non-finite number.
struct Written {
  double number = 0.0;
  std::string unit;
};
Written split_written(std::string_view text);
/// Parse and check the dimension; returns the SI value. For kTemperature, `absolute` selects
/// absolute temperature (K) versus a temperature difference. For kAngularVelocity a reciprocal time
/// counts revolutions (see above).
double parse_as(std::string_view text, Dimension expected, bool absolute = false);

/// Human-readable form of a dimension, e.g. "kg m^-3" (SI base units), "dimensionless".
std::string to_string(Dimension d);

/// The conventional SI unit name for common dimensions ("Pa", "W/(m K)", ...) or to_string(d).
std::string si_unit_name(Dimension d);

/// Multiply and divide dimensions.
Dimension operator*(Dimension a, Dimension b);
Dimension operator/(Dimension a, Dimension b);

}  // namespace gt::units
