// SPDX-License-Identifier: MIT
// `granutherm bath`: water-bath mixing temperature (forward, from a granule mass and temperature)
// and its inverse (the mean granule temperature from a measured T_mix, with its uncertainty table).
// Values carry units ("0.49 kg" or two words: 0.49 kg); every bad value exits 2 naming the option.
// From a run's output folder (--run): the bath of a feed run with heat, redone from its summary.
#include <fmt/format.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>

#include "bath_design.hpp"
#include "bath_table.hpp"
#include "commands.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/common/units.hpp"
#include "granutherm/coupling/water_bath.hpp"
#include "granutherm/io/json.hpp"

namespace gt::app {

namespace {

namespace u = gt::units;
constexpr double kC = 273.15;

using Words = std::vector<std::string>;

struct BathOptions {
  Words granule_mass, granule_T, water, water_T, vessel, heat_loss, T_mix, cp, mass_flow, collect;
  Words u_T_mix, u_water_T, u_water, u_granule_mass, u_vessel, u_heat_loss;
  Words target;  // --design: the target uncertainty of the mean granule temperature
  bool design = false;
  std::string material;
  std::string run_dir;
  std::string population;
};

std::string joined(const Words& w) {
  std::string s;
  for (const auto& x : w) s += (s.empty() ? "" : " ") + x;
  return s;
}

[[noreturn]] void bad(const std::string& option, const std::string& value, const std::string& allowed) {
  throw ConfigError("granutherm bath", 0, 0, option, value, allowed);
}

// Parses `words` as a quantity of one of `dims` (the first that matches); returns {SI value, dim index}.
std::pair<double, size_t> quantity(const std::string& option, const Words& words,
                                   std::vector<u::Dimension> dims, bool absolute,
                                   const std::string& allowed) {
  const std::string text = joined(words);
  for (size_t i = 0; i < dims.size(); ++i) {
    try {
      return {u::parse_as(text, dims[i], absolute && dims[i] == u::kTemperature), i};
    } catch (const u::UnitError&) {
    }
  }
  bad(option, text, allowed);
}

double positive(const std::string& option, const Words& w, u::Dimension d, const std::string& example) {
  const double v =
      quantity(option, w, {d}, false, "a value with unit, e.g. " + example + "; must be > 0").first;
  if (!(v > 0.0) || !std::isfinite(v)) bad(option, joined(w), "must be > 0 (e.g. " + example + ")");
  return v;
}
double non_negative(const std::string& option, const Words& w, u::Dimension d, const std::string& example) {
  const double v =
      quantity(option, w, {d}, false, "a value with unit, e.g. " + example + "; must be >= 0").first;
  if (!(v >= 0.0) || !std::isfinite(v)) bad(option, joined(w), "must be >= 0 (e.g. " + example + ")");
  return v;
}
double absolute_T(const std::string& option, const Words& w, double lo, double hi, const std::string& range) {
  const double v =
      quantity(option, w, {u::kTemperature}, true, "a temperature with unit, e.g. 20 degC; " + range).first;
  if (!(v >= lo && v <= hi)) bad(option, joined(w), range);
  return v;
}

thermal::EnthalpyCurve granule_curve(const BathOptions& o, std::string& label) {
  if (!o.cp.empty() && !o.material.empty()) bad("--cp", joined(o.cp), "give --material or --cp, not both");
  if (!o.cp.empty()) {
    const double c = positive("--cp", o.cp, u::kSpecificHeat, "1600 J/(kg K)");
    label = fmt::format("constant c_p {:.5g} J/(kg K)", c);
    return {thermal::PiecewiseLinearTable::constant(c, "--cp"), kC};
  }
  if (o.material.empty())
    bad("--material", "", "give the granule material (PA6, HDPE, LDPE, PP, PS) or --cp");
  thermal::Material m;
  try {
    m = thermal::materials::by_name(o.material);
  } catch (const ConfigError&) {
    bad("--material", o.material,
        "one of PA6, HDPE, LDPE, PP, PS (built-in c_p(T), docs/thermal.md) or use --cp");
  }
  if (m.name == "steel" || m.name == "water")
    bad("--material", o.material, "a granule polymer: PA6, HDPE, LDPE, PP, PS (or use --cp)");
  label = m.name + " c_p(T) (built-in library)";
  return {m.cp, kC};
}

void print_inputs(const BathOptions& o, const std::string& label, double m_g, const coupling::WaterBath& b,
                  double volume) {
  fmt::print("  granules       {:.6g} kg, {}\n", m_g, label);
  if (!o.mass_flow.empty())
    fmt::print("                 (= {} x {})\n", joined(o.mass_flow), joined(o.collect));
  if (volume > 0)
    fmt::print("  water          {:.6g} kg ({:.6g} L at T_w0, density {:.6g} kg/m^3)\n", b.water_mass,
               volume * 1e3, coupling::water_density(b.T_water0));
  else
    fmt::print("  water          {:.6g} kg\n", b.water_mass);
  fmt::print("  T_w0           {:.4f} degC\n", b.T_water0 - kC);
  fmt::print("  vessel         {:.6g} J/K\n", b.vessel_heat_capacity);
  fmt::print("  heat loss      {:.6g} J (+ = lost from granules + water + vessel)\n", b.heat_loss);
}

// The summary.json of a finished feed run with heat that conveyed (--run), or exit 2 naming the folder.
io::Json run_summary(const std::string& run_dir) {
  const std::filesystem::path file = std::filesystem::path(run_dir) / "summary.json";
  if (!std::filesystem::exists(file)) bad("--run", run_dir, "a run's output folder with summary.json");
  io::Json s;
  try {
    s = io::read_json_file(file);
  } catch (const std::exception& e) {
    bad("--run", file.string(), std::string("a readable summary.json: ") + e.what());
  }
  if (!s.contains("water_bath") || !s.contains("heat") || !s.at("heat").contains("granule_cp"))
    bad("--run", run_dir, "a feed-section run with heat that conveyed (its summary has `water_bath`)");
  return s;
}

// The granules' c_p(T) the run used (its summary's heat.granule_cp table).
thermal::EnthalpyCurve run_granule_curve(const io::Json& s) {
  const auto& cpj = s.at("heat").at("granule_cp");
  std::vector<double> T, v;
  for (const auto& x : cpj.at("temperatures_K").as_array()) T.push_back(x.as_double());
  for (const auto& y : cpj.at("values_J_per_kg_K").as_array()) v.push_back(y.as_double());
  return {T.size() == 1 ? thermal::PiecewiseLinearTable::constant(v[0], "run c_p")
                        : thermal::PiecewiseLinearTable(T, v, "run c_p"),
          kC};
}

// `--run OUT`: the bath of a finished feed run with heat, from its summary.json (granule c_p(T), outlet
// temperature, throughput, the case's bath) and, with --population window, its outlet log (the DEM window's
// granules with their own temperatures, scaled to the collected mass). Options given override the run's bath.
int run_bath_of_run(const BathOptions& o) {
  const std::filesystem::path dir(o.run_dir);
  const io::Json s = run_summary(o.run_dir);
  const auto& wb = s.at("water_bath");
  const thermal::EnthalpyCurve g = run_granule_curve(s);
  const thermal::EnthalpyCurve w = coupling::water_enthalpy();
  coupling::WaterBath b;
  b.T_water0 = o.water_T.empty()
                   ? wb.at("T_water0_degC").as_double() + kC
                   : absolute_T("--water-T", o.water_T, kC, kC + 100.0, "liquid water: 0-100 degC");
  if (o.water.empty()) {
    b.water_mass = wb.at("water_kg").as_double();
  } else {
    const auto [wv, wdim] = quantity("--water", o.water, {u::kMass, u::kVolume}, false,
                                     "a mass (4.99 kg) or a volume at T_w0 (5 L); must be > 0");
    b.water_mass = wdim == 1 ? coupling::water_mass_from_volume(wv, b.T_water0) : wv;
  }
  b.vessel_heat_capacity = o.vessel.empty() ? wb.at("vessel_J_per_K").as_double()
                                            : non_negative("--vessel", o.vessel, u::kHeatCapacity, "470 J/K");
  if (!o.heat_loss.empty())
    b.heat_loss = quantity("--heat-loss", o.heat_loss, {u::kEnergy}, false, "an energy, e.g. 50 J").first;
  const double t_c =
      o.collect.empty() ? wb.at("collect_s").as_double() : positive("--collect", o.collect, u::kTime, "36 s");
  const double mdot = s.at("throughput_kg_per_h").as_double() / 3600.0;
  const double m_g = mdot * t_c;
  std::vector<coupling::GranuleParcel> parcels;
  std::string from;
  if (o.population == "window") {
    // the DEM window's outlet granules (outlet_granules.csv, time >= measure_after)
    const double t0 = s.at("feed_section").at("measure_after_s").as_double();
    std::ifstream csv(dir / "outlet_granules.csv");
    std::string line;
    std::getline(csv, line);
    if (line.find("T_degC") == std::string::npos)
      bad("--run", o.run_dir, "an outlet_granules.csv with temperatures (a run with heat)");
    double m = 0.0;
    while (std::getline(csv, line)) {
      std::vector<std::string> col;
      size_t a = 0;
      for (size_t k = line.find(',');; k = line.find(',', a)) {
        col.push_back(line.substr(a, k == std::string::npos ? std::string::npos : k - a));
        if (k == std::string::npos) break;
        a = k + 1;
      }
      if (col.size() < 9 || std::stod(col[2]) < t0) continue;
      parcels.push_back({.mass = std::stod(col[1]), .T = std::stod(col[8]) + kC});
      m += parcels.back().mass;
    }
    if (parcels.empty()) bad("--run", o.run_dir, "granules that left during the measurement window");
    for (auto& p : parcels) p.mass *= m_g / m;
    from = fmt::format("the DEM window's {} outlet granules, scaled to {:.4g} kg", parcels.size(), m_g);
  } else {
    const double T_out = s.at("granule_outlet_T_mean_degC").as_double() + kC;
    parcels.push_back({.mass = m_g, .T = T_out});
    from = fmt::format("{:.4g} kg at the run's outlet temperature {:.3f} degC ({})", m_g, T_out - kC,
                       s.contains("heat_mode") ? s.at("heat_mode").as_string() : std::string("?"));
  }
  const auto r = coupling::mix_temperature(parcels, g, b, w);
  fmt::print("water bath of the run {} (docs/physics/water-bath-and-balance.md#mixing-calorimetry)\n",
             o.run_dir);
  fmt::print("  granules       {}\n", from);
  fmt::print("                 (throughput {:.4g} kg/h x {:.4g} s)\n", mdot * 3600.0, t_c);
  fmt::print("  water          {:.6g} kg at {:.4f} degC, vessel {:.6g} J/K, heat loss {:.6g} J\n",
             b.water_mass, b.T_water0 - kC, b.vessel_heat_capacity, b.heat_loss);
  fmt::print("T_mix = {:.4f} degC (bath rise {:+.4f} K; the run's summary: {:.4f} degC)\n", r.T_mix - kC,
             r.T_mix - b.T_water0, wb.at("T_mix_degC").as_double());
  return kExitOk;
}

// `--design`: water masses against the shortest collect time that meets the target uncertainty, and a table
// of water mass x collect time (the bath's rise and the uncertainty), for the mass flow and expected
// granule temperature given (or a run's, with --run).
int run_bath_design(const BathOptions& o) {
  BathDesignInputs in;
  std::string label;
  thermal::EnthalpyCurve g{thermal::PiecewiseLinearTable::constant(1.0, "none"), kC};
  if (!o.run_dir.empty()) {
    const io::Json s = run_summary(o.run_dir);
    g = run_granule_curve(s);
    label = "the run's c_p(T)";
    in.mass_flow = s.at("throughput_kg_per_h").as_double() / 3600.0;
    in.granule_T = s.at("granule_outlet_T_mean_degC").as_double() + kC;
    in.bath.T_water0 = s.at("water_bath").at("T_water0_degC").as_double() + kC;
    in.bath.vessel_heat_capacity = s.at("water_bath").at("vessel_J_per_K").as_double();
  } else {
    g = granule_curve(o, label);
    if (o.mass_flow.empty()) bad("--mass-flow", "", "--design needs the granules' mass flow, e.g. 24 kg/h");
    in.mass_flow = positive("--mass-flow", o.mass_flow, u::kMassFlow, "24 kg/h");
    if (o.granule_T.empty())
      bad("--granule-T", "", "--design needs the expected granule temperature, e.g. 30 degC");
    in.granule_T = absolute_T("--granule-T", o.granule_T, 1.0, kC + 400.0, "above 0 K and at most 400 degC");
    if (o.water_T.empty()) bad("--water-T", "", "give the bath temperature before the shot, e.g. 20 degC");
    in.bath.T_water0 = absolute_T("--water-T", o.water_T, kC, kC + 100.0, "liquid water: 0 degC to 100 degC");
    if (o.vessel.empty())
      bad("--vessel", "", "give the vessel heat capacity, e.g. 470 J/K (0 J/K to neglect it)");
    in.bath.vessel_heat_capacity = non_negative("--vessel", o.vessel, u::kHeatCapacity, "470 J/K");
  }
  if (o.target.empty()) bad("--target", "", "--design needs the target uncertainty, e.g. --target 0.5 K");
  in.target = positive("--target", o.target, u::kTemperature, "0.5 K");
  if (o.u_T_mix.empty())
    bad("--uncertainty-T-mix", "", "--design needs the probe's uncertainty, e.g. 0.01 K");
  in.u.T_mix = non_negative("--uncertainty-T-mix", o.u_T_mix, u::kTemperature, "0.01 K");
  in.u.T_water0 = o.u_water_T.empty()
                      ? in.u.T_mix
                      : non_negative("--uncertainty-water-T", o.u_water_T, u::kTemperature, "0.01 K");
  if (!o.u_vessel.empty())
    in.u.vessel_heat_capacity = non_negative("--uncertainty-vessel", o.u_vessel, u::kHeatCapacity, "50 J/K");
  if (!o.u_heat_loss.empty())
    in.u.heat_loss = non_negative("--uncertainty-heat-loss", o.u_heat_loss, u::kEnergy, "20 J");
  fmt::print("water bath design (docs/water-bath-and-balance.md#sizing-the-bath)\n");
  fmt::print("  granules       {:.4g} kg/h at {:.3f} degC, {}\n", in.mass_flow * 3600.0, in.granule_T - kC,
             label);
  fmt::print("  bath           T_w0 {:.3f} degC, vessel {:.4g} J/K\n", in.bath.T_water0 - kC,
             in.bath.vessel_heat_capacity);
  fmt::print(
      "  readings       T_mix +- {:.3g} K, T_w0 +- {:.3g} K (vessel +- {:.3g} J/K, heat loss +- {:.3g} J)\n",
      in.u.T_mix, in.u.T_water0, in.u.vessel_heat_capacity, in.u.heat_loss);
  fmt::print("  target         mean granule temperature +- {:.3g} K\n", in.target);
  const std::vector<double> litres = {1, 2, 5, 10, 20};
  fmt::print("shortest collect time per water volume (at T_w0)\n");
  fmt::print("  {:>8} {:>12} {:>12} {:>12} {:>14}\n", "water [L]", "collect [s]", "granules [kg]", "rise [K]",
             "uncertainty [K]");
  for (double L : litres) {
    const double mw = coupling::water_mass_from_volume(L * 1e-3, in.bath.T_water0);
    const BathDesignPoint p = shortest_collect(in, g, mw);
    if (p.collect_s == 0.0)
      fmt::print("  {:>8.3g} {:>12} (not within 3600 s)\n", L, "-");
    else
      fmt::print("  {:>8.3g} {:>12.1f} {:>12.4g} {:>12.3f} {:>14.3g}\n", L, p.collect_s,
                 in.mass_flow * p.collect_s, p.rise_K, p.uncertainty_K);
  }
  const std::vector<double> times = {10, 20, 36, 60, 120};
  fmt::print("uncertainty [K] (bath rise [K]) by water volume and collect time\n  {:>8}", "water [L]");
  for (double t : times) fmt::print(" {:>15}", fmt::format("{:g} s", t));
  fmt::print("\n");
  for (double L : litres) {
    const double mw = coupling::water_mass_from_volume(L * 1e-3, in.bath.T_water0);
    fmt::print("  {:>8.3g}", L);
    for (double t : times) {
      const BathDesignPoint p = bath_design_point(in, g, mw, t);
      fmt::print(" {:>15}", fmt::format("{:.3g} ({:.2g})", p.uncertainty_K, p.rise_K));
    }
    fmt::print("\n");
  }
  fmt::print(
      "a larger rise resolves the mean better but loses more heat to the room during collection and "
      "mixing (not modelled: keep it small, or measure the loss by the cooling-curve extrapolation)\n");
  return kExitOk;
}

int run_bath(const BathOptions& o) {
  if (o.design) return run_bath_design(o);
  if (!o.run_dir.empty()) return run_bath_of_run(o);
  if (!o.population.empty()) bad("--population", o.population, "only with --run");
  std::string label;
  const thermal::EnthalpyCurve g = granule_curve(o, label);
  const thermal::EnthalpyCurve w = coupling::water_enthalpy();

  coupling::WaterBath b;
  if (o.water_T.empty()) bad("--water-T", "", "give the bath temperature before the shot, e.g. 20 degC");
  b.T_water0 = absolute_T("--water-T", o.water_T, kC, kC + 100.0, "liquid water: 0 degC to 100 degC");
  if (o.water.empty()) bad("--water", "", "give the water as a mass (4.99 kg) or a volume at T_w0 (5 L)");
  const auto [wv, wdim] = quantity("--water", o.water, {u::kMass, u::kVolume}, false,
                                   "a mass (4.99 kg) or a volume at T_w0 (5 L); must be > 0");
  if (!(wv > 0.0) || !std::isfinite(wv)) bad("--water", joined(o.water), "must be > 0 (4.99 kg or 5 L)");
  const double volume = wdim == 1 ? wv : 0.0;
  b.water_mass = wdim == 1 ? coupling::water_mass_from_volume(wv, b.T_water0) : wv;
  if (o.vessel.empty())
    bad("--vessel", "", "give the vessel heat capacity, e.g. 470 J/K (0 J/K to neglect it)");
  b.vessel_heat_capacity = non_negative("--vessel", o.vessel, u::kHeatCapacity, "470 J/K");
  if (!o.heat_loss.empty()) {
    b.heat_loss =
        quantity("--heat-loss", o.heat_loss, {u::kEnergy}, false, "an energy, e.g. 50 J (+ = lost)").first;
    if (!std::isfinite(b.heat_loss)) bad("--heat-loss", joined(o.heat_loss), "must be finite");
  }

  double m_g = 0.0;
  if (!o.granule_mass.empty() && !o.mass_flow.empty())
    bad("--mass-flow", joined(o.mass_flow), "give --granule-mass or --mass-flow with --collect, not both");
  if (!o.granule_mass.empty()) {
    m_g = positive("--granule-mass", o.granule_mass, u::kMass, "0.49 kg");
  } else if (!o.mass_flow.empty()) {
    if (o.collect.empty()) bad("--collect", "", "--mass-flow needs the collection time, e.g. --collect 36 s");
    m_g = positive("--mass-flow", o.mass_flow, u::kMassFlow, "49 kg/h") *
          positive("--collect", o.collect, u::kTime, "36 s");
  } else {
    bad("--granule-mass", "", "give the granule mass in the bath (0.49 kg) or --mass-flow and --collect");
  }

  if (o.granule_T.empty() == o.T_mix.empty())
    bad(o.T_mix.empty() ? "--granule-T" : "--T-mix", o.T_mix.empty() ? "" : joined(o.T_mix),
        "give exactly one: --granule-T (forward: T_mix) or --T-mix (inverse: mean granule temperature)");

  if (!o.granule_T.empty()) {
    const double Tg =
        absolute_T("--granule-T", o.granule_T, 1.0, kC + 400.0, "above 0 K and at most 400 degC");
    fmt::print("water bath, forward (docs/physics/water-bath-and-balance.md#mixing-calorimetry)\n");
    print_inputs(o, label, m_g, b, volume);
    fmt::print("  granule T      {:.4f} degC\n", Tg - kC);
    const auto r = coupling::mix_temperature(m_g, Tg, g, b, w);
    const auto inv = coupling::mean_granule_temperature(m_g, r.T_mix, g, b, w);
    fmt::print("T_mix = {:.4f} degC (bath rise {:+.4f} K)\n", r.T_mix - kC, r.T_mix - b.T_water0);
    fmt::print("  heat released by the granules  {:.6g} J\n", r.granule_heat_released);
    fmt::print("  heat gained by the water       {:.6g} J\n", r.water_heat_gained);
    fmt::print("  heat gained by the vessel      {:.6g} J\n", r.vessel_heat_gained);
    fmt::print("  heat lost                      {:.6g} J\n", b.heat_loss);
    fmt::print("  balance residual               {:.3g} J ({} iterations)\n", r.residual, r.iterations);
    fmt::print(
        "  sensitivity dT_g/dT_mix        {:.4g} K/K: a 0.01 K error in T_mix is {:.3g} K on the granule "
        "mean\n",
        inv.dTg_dTmix, 0.01 * inv.dTg_dTmix);
    return kExitOk;
  }

  const double Tm = absolute_T("--T-mix", o.T_mix, kC, kC + 100.0, "liquid water: 0 degC to 100 degC");
  coupling::BathUncertainties un;
  auto opt_nn = [&](const char* name, const Words& words, u::Dimension d, const char* ex, double& target) {
    if (!words.empty()) target = non_negative(name, words, d, ex);
  };
  opt_nn("--uncertainty-T-mix", o.u_T_mix, u::kTemperature, "0.05 K", un.T_mix);
  opt_nn("--uncertainty-water-T", o.u_water_T, u::kTemperature, "0.05 K", un.T_water0);
  if (!o.u_water.empty()) {
    const auto [v, d] = quantity("--uncertainty-water", o.u_water, {u::kMass, u::kVolume}, false,
                                 "a mass (5 g) or a volume (5 mL); must be >= 0");
    if (!(v >= 0.0)) bad("--uncertainty-water", joined(o.u_water), "must be >= 0");
    un.water_mass = d == 1 ? v * coupling::water_density(b.T_water0) : v;
  }
  opt_nn("--uncertainty-granule-mass", o.u_granule_mass, u::kMass, "2 g", un.granule_mass);
  opt_nn("--uncertainty-vessel", o.u_vessel, u::kHeatCapacity, "50 J/K", un.vessel_heat_capacity);
  opt_nn("--uncertainty-heat-loss", o.u_heat_loss, u::kEnergy, "20 J", un.heat_loss);
  if (!(Tm > 0.0)) bad("--T-mix", joined(o.T_mix), "must be > 0 K");
  fmt::print("water bath, inverse (docs/physics/water-bath-and-balance.md#inverse)\n");
  print_inputs(o, label, m_g, b, volume);
  fmt::print("  T_mix          {:.4f} degC (bath rise {:+.4f} K)\n", Tm - kC, Tm - b.T_water0);
  const auto r = coupling::mean_granule_temperature(m_g, Tm, g, b, w, un);
  fmt::print("mean granule temperature (mass-averaged enthalpy) = {:.3f} degC +/- {:.3g} K\n",
             r.T_granule_mean - kC, r.uncertainty);
  fmt::print("  heat released by the granules  {:.6g} J\n", r.heat_released);
  fmt::print("  sensitivity dT_g/dT_mix        {:.4g} K/K\n", r.dTg_dTmix);
  print_uncertainty_table(r);
  return kExitOk;
}

}  // namespace

void register_bath(CLI::App& app, Action& action) {
  auto o = std::make_shared<BathOptions>();
  auto* cmd = app.add_subcommand(
      "bath",
      "water-bath mixing temperature (--granule-T) or its inverse, the mean granule temperature (--T-mix); "
      "values with units, e.g. --water 5 L --water-T 20 degC");
  auto q = [&](const char* name, Words& target, const char* help) {
    cmd->add_option(name, target, help)->expected(1, 2);
  };
  q("--granule-mass", o->granule_mass, "granule mass in the bath, e.g. 0.49 kg");
  q("--mass-flow", o->mass_flow, "instead of --granule-mass: mass flow, e.g. 49 kg/h (with --collect)");
  q("--collect", o->collect, "collection time with --mass-flow, e.g. 36 s");
  q("--granule-T", o->granule_T, "forward: granule temperature, e.g. 40 degC");
  q("--T-mix", o->T_mix, "inverse: measured mixing temperature, e.g. 20.72 degC");
  cmd->add_option("--material", o->material, "granule material: PA6, HDPE, LDPE, PP, PS (built-in c_p(T))");
  q("--cp", o->cp, "instead of --material: constant granule c_p, e.g. 1600 J/(kg K)");
  q("--water", o->water, "water mass (4.99 kg) or volume at --water-T (5 L)");
  q("--water-T", o->water_T, "water temperature before the shot, e.g. 20 degC");
  q("--vessel", o->vessel, "heat capacity of vessel + stirrer + sensor, e.g. 470 J/K");
  q("--heat-loss", o->heat_loss, "heat lost from the system during the shot (+ = lost), default 0 J");
  q("--uncertainty-T-mix", o->u_T_mix, "standard uncertainty of T_mix, e.g. 0.05 K");
  q("--uncertainty-water-T", o->u_water_T, "of T_w0, e.g. 0.05 K");
  q("--uncertainty-water", o->u_water, "of the water mass or volume, e.g. 5 g");
  q("--uncertainty-granule-mass", o->u_granule_mass, "of the granule mass, e.g. 2 g");
  q("--uncertainty-vessel", o->u_vessel, "of the vessel heat capacity, e.g. 50 J/K");
  q("--uncertainty-heat-loss", o->u_heat_loss, "of the heat loss, e.g. 20 J");
  cmd->add_flag("--design", o->design,
                "size the bath: the shortest collect time per water volume that resolves the mean granule "
                "temperature to --target, given --mass-flow, --granule-T, --water-T, --vessel and "
                "--uncertainty-T-mix (or --run)");
  q("--target", o->target,
    "with --design: the target standard uncertainty of the mean granule T, e.g. 0.5 K");
  cmd->add_option(
      "--run", o->run_dir,
      "a finished feed run with heat: its bath (summary.json); --water, --water-T, --vessel, --collect, "
      "--heat-loss override the run's");
  cmd->add_option(
         "--population", o->population,
         "with --run: steady (default: all at the run's outlet temperature) or window (the DEM window's "
         "outlet granules with their own temperatures)")
      ->check(CLI::IsMember({"steady", "window"}));
  cmd->callback([&action, o] { action = [o] { return run_bath(*o); }; });
}

}  // namespace gt::app
