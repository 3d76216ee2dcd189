// SPDX-License-Identifier: MIT
// `granutherm thermocouples RUN [RUN ...]`: where to put the barrel's thermocouples. For finished feed runs
// with heat (each a steady barrel field, OUT/barrel_temperature.csv, and the model's bore heat flow,
// summary.json barrel_heat_flow_W), the error of the 3-pair estimate (docs/water-bath-and-balance.md,
// "Thermocouple pairs": Q' = 2 pi k (T_in - T_out)/ln(r_out/r_in) per pair, linear between the pairs and
// constant beyond them over the barrel's length) against the model's flow, for the case's own placement and
// for every placement of 3 axial positions x 2 depths on a grid within the barrel's constraints (after the
// hopper opening, inside the steel, clear of the cooling bores' ring); it proposes those whose largest error
// over the runs is smallest. The field is read as the thermocouple model reads it (thermal::Barrel::
// temperature_at: linear along z between cell centres, linear in ln r between them).
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "commands.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/coupling/thermal_from_case.hpp"
#include "granutherm/feed/from_case.hpp"
#include "granutherm/feed/screw_geometry.hpp"
#include "granutherm/io/h5.hpp"
#include "granutherm/io/json.hpp"
#include "granutherm/thermal/thermocouple.hpp"

namespace gt::app {

namespace {

namespace fs = std::filesystem;

[[noreturn]] void bad(const std::string& value, const std::string& allowed) {
  throw ConfigError("granutherm thermocouples", 0, 0, "RUN", value, allowed);
}

// The steady barrel field of a run and what the estimate needs of its case.
struct RunField {
  std::string name;
  std::vector<double> zc, rc;  // cell centres
  std::vector<double> T;       // [iz * nr + ir] [K]
  thermal::Material steel;
  double bore = 0.0, outer = 0.0, length = 0.0, hopper_end = 0.0;
  double ring_in = 0.0, ring_out = 0.0;  // the cooling bores' ring (0, 0: none)
  double true_flow = 0.0, run_estimate = 0.0;
  std::vector<std::array<double, 3>> placement;  // the case's sensors: z, inner depth, outer depth

  // thermal::Barrel::temperature_at on the file's cells
  double at(double z, double r) const {
    const int nz = static_cast<int>(zc.size()), nr = static_cast<int>(rc.size());
    const double dz = zc.size() > 1 ? zc[1] - zc[0] : 2.0 * zc[0];
    const double s = z / dz - 0.5;
    const int j0 = std::clamp(static_cast<int>(std::floor(s)), 0, nz - 1), j1 = std::min(j0 + 1, nz - 1);
    const double wz = j1 == j0 ? 0.0 : std::clamp(s - j0, 0.0, 1.0);
    auto radial = [&](int iz) {
      const double* row = &T[static_cast<size_t>(iz) * rc.size()];
      if (nr == 1) return row[0];
      int i = 0;
      while (i < nr - 2 && r > rc[static_cast<size_t>(i) + 1]) ++i;
      const double x0 = std::log(rc[static_cast<size_t>(i)]), x1 = std::log(rc[static_cast<size_t>(i) + 1]);
      return row[i] + (std::log(r) - x0) / (x1 - x0) * (row[i + 1] - row[i]);
    };
    return radial(j0) + wz * (radial(j1) - radial(j0));
  }

  // the 3-pair (n-pair) estimate of the bore's heat flow over the barrel [W]
  double estimate(const std::vector<std::array<double, 3>>& pairs) const {
    std::vector<std::pair<double, double>> samples;
    for (const auto& p : pairs) {
      const double ri = bore + p[1], ro = bore + p[2];
      const double Ti = at(p[0], ri), To = at(p[0], ro);
      samples.emplace_back(p[0],
                           thermal::radial_heat_flow_per_length(steel.k(0.5 * (Ti + To)), ri, Ti, ro, To));
    }
    return thermal::integrate_axial(std::move(samples), 0.0, length);
  }
};

RunField read_run(const std::string& dir) {
  RunField f;
  f.name = dir;
  const fs::path d(dir);
  if (!fs::exists(d / "summary.json") || !fs::exists(d / "barrel_temperature.csv") ||
      !fs::exists(d / "run.h5"))
    bad(dir, "a feed run's output folder with heat: summary.json, barrel_temperature.csv, run.h5");
  const io::Json s = io::read_json_file(d / "summary.json");
  if (!s.contains("barrel_heat_flow_W"))
    bad(dir, "a feed run with heat (summary.json has barrel_heat_flow_W)");
  f.true_flow = s.at("barrel_heat_flow_W").as_double();
  if (s.contains("barrel_heat_flow_thermocouples_W"))
    f.run_estimate = s.at("barrel_heat_flow_thermocouples_W").as_double();
  std::string yaml;
  {
    io::h5::File h(d.string() + "/run.h5", io::h5::File::Mode::kReadOnly);
    yaml = h.root().open_group("meta").read_string_attribute("case_yaml");
  }
  const config::ResolvedCase c =
      config::load_case_text(yaml, dir + "/run.h5:/meta/case_yaml", config::case_schema());
  const feed::FeedGeometry g = feed::read_feed_geometry(c);
  const feed::ScrewBarrelGeometry geo(g.screw, g.grooves, g.hopper, g.flange);
  f.bore = geo.bore_radius();
  f.outer = 0.5 * c.si("heat.barrel.outer_diameter");
  f.length = g.plate ? g.flange.z_m : g.screw.z_end_m;
  f.hopper_end = g.hopper.z_end_m;
  f.steel = coupling::read_thermal_material(c, c.text("barrel.material"));
  if (c.has("heat.barrel.cooling.kind") && c.text("heat.barrel.cooling.kind") == "bores") {
    const double pitch = 0.5 * c.si("heat.barrel.cooling.pitch_diameter"),
                 rb = 0.5 * c.si("heat.barrel.cooling.bore_diameter");
    f.ring_in = pitch - rb, f.ring_out = pitch + rb;
  }
  // the case's pairs: two sensors at one z, the shallower one inner
  std::vector<std::pair<double, double>> zd;
  for (const auto& t : s.at("thermocouples").as_array())
    zd.emplace_back(t.at("z_m").as_double(), t.at("depth_m").as_double());
  std::sort(zd.begin(), zd.end());
  for (size_t k = 0; k + 1 < zd.size(); ++k)
    if (zd[k + 1].first == zd[k].first)
      f.placement.push_back({zd[k].first, zd[k].second, zd[k + 1].second}), ++k;
  // the field: rows z, r, T (degC), z outer loop
  std::ifstream csv(d / "barrel_temperature.csv");
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    double z, r, T;
    char comma;
    std::istringstream in(line);
    if (!(in >> z >> comma >> r >> comma >> T))
      bad(dir, "a readable barrel_temperature.csv (z_m,r_m,T_degC)");
    if (f.zc.empty() || z != f.zc.back()) f.zc.push_back(z);
    if (f.zc.size() == 1) f.rc.push_back(r);
    f.T.push_back(T + 273.15);
  }
  if (f.zc.empty() || f.T.size() != f.zc.size() * f.rc.size())
    bad(dir, "a barrel_temperature.csv on a (z, r) grid");
  return f;
}

struct Placement {
  std::array<double, 3> z{};
  double d_in = 0.0, d_out = 0.0;
  double worst = 0.0;  // the largest |error| over the runs, relative
  std::vector<std::array<double, 3>> pairs() const {
    return {{z[0], d_in, d_out}, {z[1], d_in, d_out}, {z[2], d_in, d_out}};
  }
};

struct Options {
  std::vector<std::string> runs;
  double z_step_mm = 5.0, depth_step_mm = 1.0;
  int top = 5;
  double target = 0.05;
};

int run_thermocouples(const Options& o) {
  std::vector<RunField> runs;
  for (const auto& r : o.runs) runs.push_back(read_run(r));
  const RunField& a = runs.front();
  for (const RunField& r : runs)
    if (r.bore != a.bore || r.outer != a.outer || r.length != a.length)
      bad(r.name, "runs of one barrel (the same bore, outer diameter and length)");
  fmt::print("thermocouple placement: the 3-pair estimate of the bore's heat flow against the model's\n");
  fmt::print(
      "  barrel: bore radius {:.4g} mm, outer {:.4g} mm, length {:.4g} mm, hopper opening to {:.4g} mm",
      a.bore * 1e3, a.outer * 1e3, a.length * 1e3, a.hopper_end * 1e3);
  if (a.ring_out > 0.0)
    fmt::print(", cooling bores' ring {:.4g}-{:.4g} mm", a.ring_in * 1e3, a.ring_out * 1e3);
  fmt::print(
      "\n  run                                   model [W]  case's pairs [W]  error  (the run's own {})\n",
      "estimate");
  for (const RunField& r : runs) {
    const double e = r.estimate(r.placement);
    fmt::print("  {:<36} {:>10.4g} {:>17.4g} {:>+6.1f} %  ({:.4g} W)\n", r.name, r.true_flow, e,
               100.0 * (e / r.true_flow - 1.0), r.run_estimate);
  }
  // candidates: z on a grid after the opening, depths on a grid inside the steel and clear of the ring
  const double margin = 2e-3;
  std::vector<double> zs, ds;
  for (double z = a.hopper_end + margin; z <= a.length - margin + 1e-12; z += o.z_step_mm * 1e-3)
    zs.push_back(z);
  for (double d = 1e-3; a.bore + d <= a.outer - 1e-3 + 1e-12; d += o.depth_step_mm * 1e-3) {
    const double r = a.bore + d;
    if (a.ring_out > 0.0 && r > a.ring_in - 1e-3 && r < a.ring_out + 1e-3) continue;
    ds.push_back(d);
  }
  std::vector<Placement> best;
  for (size_t i = 0; i < zs.size(); ++i)
    for (size_t j = i + 1; j < zs.size(); ++j)
      for (size_t k = j + 1; k < zs.size(); ++k)
        for (size_t p = 0; p < ds.size(); ++p)
          for (size_t q = p + 1; q < ds.size(); ++q) {
            Placement c{.z = {zs[i], zs[j], zs[k]}, .d_in = ds[p], .d_out = ds[q], .worst = 0.0};
            for (const RunField& r : runs)
              c.worst = std::max(c.worst, std::abs(r.estimate(c.pairs()) / r.true_flow - 1.0));
            if (best.size() < static_cast<size_t>(o.top) || c.worst < best.back().worst) {
              best.push_back(c);
              std::sort(best.begin(), best.end(),
                        [](const Placement& x, const Placement& y) { return x.worst < y.worst; });
              if (best.size() > static_cast<size_t>(o.top)) best.pop_back();
            }
          }
  fmt::print(
      "searched {} axial triples x {} depth pairs (z every {:g} mm from {:.4g} mm, depths every {:g} mm)\n",
      zs.size() * (zs.size() - 1) * (zs.size() - 2) / 6, ds.size() * (ds.size() - 1) / 2, o.z_step_mm,
      zs.empty() ? 0.0 : zs.front() * 1e3, o.depth_step_mm);
  fmt::print("proposed placements (largest |error| over the runs; target {:.3g} %)\n", 100.0 * o.target);
  for (const Placement& c : best) {
    fmt::print("  z {:.4g}, {:.4g}, {:.4g} mm; depths {:.4g} and {:.4g} mm: {:.2f} %", c.z[0] * 1e3,
               c.z[1] * 1e3, c.z[2] * 1e3, c.d_in * 1e3, c.d_out * 1e3, 100.0 * c.worst);
    for (const RunField& r : runs)
      fmt::print(" [{:+.2f} %]", 100.0 * (r.estimate(c.pairs()) / r.true_flow - 1.0));
    fmt::print("{}\n", c.worst <= o.target ? "" : "  (misses the target)");
  }
  return kExitOk;
}

}  // namespace

void register_thermocouples(CLI::App& app, Action& action) {
  auto o = std::make_shared<Options>();
  auto* cmd = app.add_subcommand(
      "thermocouples",
      "where to put the barrel's thermocouples: the 3-pair heat-flow estimate's error against the model for "
      "finished feed runs with heat, and the placements (3 axial x 2 depths) that keep it smallest");
  cmd->add_option("runs", o->runs, "output folders of feed runs with heat (the same barrel)")->required();
  cmd->add_option("--z-step", o->z_step_mm, "axial grid of the search [mm]")->check(CLI::Range(0.5, 100.0));
  cmd->add_option("--depth-step", o->depth_step_mm, "depth grid of the search [mm]")
      ->check(CLI::Range(0.2, 20.0));
  cmd->add_option("--top", o->top, "how many placements to list")->check(CLI::Range(1, 100));
  cmd->add_option("--target", o->target, "the error target, relative (default 0.05)")
      ->check(CLI::Range(0.0, 1.0));
  cmd->callback([&action, o] { action = [o] { return run_thermocouples(*o); }; });
}

}  // namespace gt::app
