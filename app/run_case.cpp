// SPDX-License-Identifier: MIT
// The run verb: case -> scenario -> output folder. The steps:
//   1. read and validate the case (bad input throws ConfigError before anything is written);
//   2. set the thread count, install the SIGINT/SIGTERM handlers;
//   3. open the output (run.h5 + run.xmf, the resolved case and versions in /meta);
//   4. run the scenario with progress lines;
//   5. write summary.json atomically; on failure or interruption flush what was written and exit 3 / 130.
#include "run_case.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include <fmt/format.h>

#include "granutherm/common/error.hpp"
#include "granutherm/common/progress.hpp"
#include "granutherm/common/signals.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/feed/run.hpp"
#include "granutherm/io/atomic_file.hpp"
#include "granutherm/io/json.hpp"
#include "granutherm/io/run_output.hpp"
#include "granutherm/shear_bed/shear_bed.hpp"

namespace gt::app {

namespace {

// The test-stand answers of a feed run with heat.
void print_feed_heat(const io::Json& s) {
  const auto& h = s.at("heat");
  if (h.contains("bridge") && h.at("bridge").contains("time_s")) {
    const auto& b = h.at("bridge");
    fmt::print(
        "  heat                      mode bridged: {:.4g} min of operation after the DEM window, {} "
        "(stored energy changing at {:.2g} of the heat input)\n",
        b.at("time_s").as_double() / 60.0, b.at("steady").as_bool() ? "steady" : "NOT steady yet",
        b.at("storage_rate_rel").as_double());
  } else {
    fmt::print(
        "  heat                      mode coupled: from the DEM window alone (the barrel has warmed for "
        "{:.3g} s only){}\n",
        s.at("simulated_time_s").as_double(),
        h.contains("bridge") ? "; bridge " + h.at("bridge").at("note").as_string() : std::string());
  }
  if (s.contains("thermocouples")) {
    fmt::print("  thermocouples            ");
    for (const auto& t : s.at("thermocouples").as_array())
      fmt::print(" {} {:.3f} degC,", t.at("name").as_string(), t.at("T_degC").as_double());
    fmt::print("\n");
  }
  fmt::print("  barrel heat flow          {:.4g} W into the barrel through the bore",
             s.at("barrel_heat_flow_W").as_double());
  if (s.contains("barrel_heat_flow_thermocouples_W"))
    fmt::print(" (implied by the thermocouple pairs: {:.4g} W)",
               s.at("barrel_heat_flow_thermocouples_W").as_double());
  if (s.contains("granule_outlet_T_mean_degC"))
    fmt::print("\n  granule outlet T          {:.4g} degC (feed {:.4g} degC)\n",
               s.at("granule_outlet_T_mean_degC").as_double(), s.at("granule_feed_T_degC").as_double());
  else
    fmt::print("\n  granule outlet T          - (no granule left; feed {:.4g} degC)\n",
               s.at("granule_feed_T_degC").as_double());
  if (s.contains("water_bath")) {
    const auto& w = s.at("water_bath");
    fmt::print(
        "  water bath                {:.4g} kg of granules ({:.4g} s) into {:.4g} kg water at {:.4g} degC: "
        "T_mix {:.4f} degC\n",
        w.at("granule_mass_kg").as_double(), w.at("collect_s").as_double(), w.at("water_kg").as_double(),
        w.at("T_water0_degC").as_double(), w.at("T_mix_degC").as_double());
  }
  if (s.contains("enthalpy_balance_W")) {
    const auto& e = s.at("enthalpy_balance_W");
    fmt::print(
        "  enthalpy balance          m_dot dh {:.4g} W + pressure work {:.4g} W = W_diss {:.4g} W + Q_dot "
        "{:.4g} W; residual {:.3g} W ({:.2g} % of W_diss)\n",
        e.at("m_dot_dh").as_double(), e.at("pressure_work").as_double(), e.at("W_diss").as_double(),
        e.at("Q_dot").as_double(), e.at("residual").as_double(), 100.0 * e.at("residual_rel").as_double());
  }
}

// Pinches (dem/guards.hpp): contact-steps beyond the pinch level that did not stop the run.
void print_pinches(const io::Json& p) {
  if (p.at("contact_steps").as_int() == 0) {
    fmt::print("  pinches                   none beyond {:.0f} % of the radius\n",
               100.0 * p.at("above_fraction_of_radius").as_double());
    return;
  }
  const auto& L = p.at("largest");
  const auto& x = L.at("position_m");
  fmt::print(
      "  pinches                   {} contact-steps beyond {:.0f} % of the radius (the contact law's "
      "small-strain "
      "basis is far exceeded there), {:.2g} % of the dissipation; the largest {:.1f} %, granule {} - {} at z "
      "= "
      "{:.1f} mm, t = {:.4g} s\n",
      p.at("contact_steps").as_int(), 100.0 * p.at("above_fraction_of_radius").as_double(),
      100.0 * p.at("share_of_dissipation").as_double(), 100.0 * L.at("fraction_of_radius").as_double(),
      L.at("granule").as_int(),
      L.contains("partner_granule") ? "granule " + std::to_string(L.at("partner_granule").as_int())
                                    : L.at("surface").as_string(),
      1e3 * x.at(2).as_double(), L.at("time_s").as_double());
  for (const auto& s : p.at("by_surface").as_array())
    fmt::print("    {:<22}  {} contact-steps, at most {:.1f} %, {:.3g} J ({:.2g} % of its dissipation)\n",
               s.at("surface").as_string(), s.at("contact_steps").as_int(),
               100.0 * s.at("max_fraction_of_radius").as_double(), s.at("dissipated_J").as_double(),
               100.0 * s.at("share_of_surface_dissipation").as_double());
  // where along the screw: the three bins with the most
  std::vector<io::Json> bins(p.at("along_z").as_array().begin(), p.at("along_z").as_array().end());
  std::stable_sort(bins.begin(), bins.end(), [](const io::Json& a, const io::Json& b) {
    return a.at("contact_steps").as_int() > b.at("contact_steps").as_int();
  });
  std::string where;
  for (size_t k = 0; k < std::min<size_t>(3, bins.size()); ++k)
    where +=
        fmt::format("{}z {:.1f} to {:.1f} mm: {}", k ? "; " : "", 1e3 * bins[k].at("z_from_m").as_double(),
                    1e3 * bins[k].at("z_to_m").as_double(), bins[k].at("contact_steps").as_int());
  fmt::print("    most along the axis      {}\n", where);
}

// " +- se" of an answer whose standard error the summary has (feed runs: revolutions as batch means)
std::string pm(const io::Json& s, const char* key) {
  return s.contains(key) ? fmt::format(" +- {:.2g}", s.at(key).as_double()) : std::string();
}

// Whether the window was at steady state, in words: reached, or why not (the failing criteria).
void print_stationarity(const io::Json& b) {
  const bool ok = b.at("stationary").as_bool();
  const long long n = b.at("revolutions_in_window").as_int();
  std::string failing;
  for (const auto& k : b.at("criteria").as_array())
    if (!k.at("pass").as_bool())
      failing += fmt::format("{}{} {} > {:.3g}", failing.empty() ? "" : ", ", k.at("name").as_string(),
                             k.at("value").is_string() ? k.at("value").as_string()
                                                       : fmt::format("{:.3g}", k.at("value").as_double()),
                             k.at("limit").as_double());
  if (n < b.at("revolutions_needed").as_int())
    failing += fmt::format("{}{} whole revolutions in the window, {} needed", failing.empty() ? "" : ", ", n,
                           b.at("revolutions_needed").as_int());
  const std::string ended = b.at("ended_by").as_string();
  if (ok)
    fmt::print("  steady state              reached: steady and precise over the window's {} revolutions{}\n",
               n, ended == "stationary" ? " (the run stopped there)" : "");
  else if (ended == "limit")
    fmt::print(
        "  steady state              NOT REACHED: the run ended at its limit ({:.4g} s) before its "
        "answers were steady and precise; failing: {}\n",
        b.at("limit_s").as_double(), failing);
  else
    fmt::print("  steady state              NOT REACHED in the window ({} whole revolutions); failing: {}\n",
               n, failing);
}

void print_answers(const io::Json& s) {
  fmt::print("\nanswers ({:.4g} s simulated, {} granules, {} threads, wall time {:.1f} s)\n",
             s.at("simulated_time_s").as_double(), s.at("granules").at("count").as_int(),
             s.at("threads").as_int(), s.at("wall_time_s").as_double());
  fmt::print("  time step                 {:.4g} s (Rayleigh time {:.4g} s, limited by {})\n",
             s.at("time_step_s").as_double(), s.at("rayleigh_time_step_s").as_double(),
             s.at("time_step_limited_by").as_string());
  if (s.contains("shear_bed")) {
    const auto& b = s.at("shear_bed");
    fmt::print("  plate pressure            {:.4g} MPa (set {:.4g} MPa)\n",
               b.at("plate_pressure_Pa").as_double() * 1e-6, b.at("set_pressure_Pa").as_double() * 1e-6);
    fmt::print("  coordination number       {:.3f}\n", b.at("coordination_number").as_double());
    fmt::print("  solid fraction            {:.3f} (bed height {:.2f} mm)\n",
               b.at("solid_fraction").as_double(), b.at("bed_height_m").as_double() * 1e3);
    fmt::print("  bottom-wall force ratio   {:.3f} (|F_x / F_z|)\n",
               b.at("bottom_wall_friction_ratio").as_double());
  }
  if (s.contains("feed_section")) {
    const auto& f = s.at("feed_section");
    const auto& st = f.at("throughput_stationarity_kg_per_h");
    fmt::print("  screw                     {:.4g} rpm, Pi_N {:.3g}, back pressure {:.4g} bar\n",
               s.at("screw_speed_rpm").as_double(), s.at("pi_N").as_double(),
               s.at("back_pressure_bar").as_double());
    fmt::print("  measurement window        {:.4g} s from t = {:.4g} s ({} contact samples)\n",
               f.at("window_s").as_double(), f.at("measure_after_s").as_double(), f.at("samples").as_int());
    if (s.contains("stationarity")) print_stationarity(s.at("stationarity"));
    const auto& rt = f.at("residence_time");
    fmt::print(
        "  outlet mass fed by hopper {:.0f} % of the window's outflow{} (the rest: the initial fill)\n",
        100.0 * rt.at("window_outlet_mass_share_hopper_fed").as_double(),
        rt.contains("window_hopper_fed_mass_mean_s")
            ? fmt::format(", mean residence {:.3g} s", rt.at("window_hopper_fed_mass_mean_s").as_double())
            : std::string());
    fmt::print(
        "  throughput                {:.4g}{} kg/h ({}: first half {:.4g}, second half {:.4g} +- {:.2g} "
        "kg/h)\n",
        s.at("throughput_kg_per_h").as_double(), pm(s, "throughput_std_error_kg_per_h"),
        st.at("stationary").as_bool() ? "stationary" : "NOT stationary", st.at("first_half").as_double(),
        st.at("second_half").as_double(), st.at("difference_std_error").as_double());
    fmt::print("  screw torque              {:.4g}{} N m (drive power from torque {:.4g} W)\n",
               s.at("torque_Nm").as_double(), pm(s, "torque_std_error_Nm"),
               s.at("drive_power_from_torque_W").as_double());
    if (s.contains("specific_drive_power_J_per_g"))
      fmt::print("  specific drive power      {:.4g}{} J/g\n",
                 s.at("specific_drive_power_J_per_g").as_double(),
                 pm(s, "specific_drive_power_std_error_J_per_g"));
    else
      fmt::print("  specific drive power      - ({})\n", s.at("specific_drive_power_note").as_string());
    if (f.contains("outlet_plate_force_mean_N"))
      fmt::print(
          "  outlet plate              mean force {:.4g} N of the set {:.4g} N (p x annulus), mean {:.4g} "
          "bar; opening mean {:.3g} mm, max {:.3g} mm, closed {:.0f} % of the window\n",
          f.at("outlet_plate_force_mean_N").as_double(), f.at("outlet_plate_force_set_N").as_double(),
          f.at("outlet_plate_pressure_mean_bar").as_double(),
          f.at("outlet_plate_opening_mean_mm").as_double(), f.at("outlet_plate_opening_max_mm").as_double(),
          100.0 * f.at("outlet_plate_closed_fraction").as_double());
    else
      fmt::print("  outlet zone               mean force {:.4g} N of the set {:.4g} N (p x channel area)\n",
                 f.at("outlet_zone_force_mean_N").as_double(), f.at("outlet_zone_force_set_N").as_double());
    if (f.contains("pinches")) print_pinches(f.at("pinches"));
    const auto& e = s.at("power_estimator_W");
    fmt::print("  seed estimator P_i        barrel {:.4g} W, screw {:.4g} W, granule {:.4g} W\n",
               e.at("barrel").as_double(), e.at("screw").as_double(), e.at("granule").as_double());
    if (s.contains("block_flow")) {
      const auto& b = s.at("block_flow");
      if (b.at("can_build_pressure").as_bool())
        fmt::print(
            "  block flow (Darnell-Mol)  throughput {:.4g} kg/h, drive {:.4g} W, torque {:.4g} N m, {:.4g} "
            "J/g\n",
            b.at("throughput_kg_per_h").as_double(), b.at("drive_power_W").as_double(),
            b.at("torque_Nm").as_double(), b.at("specific_drive_power_J_per_g").as_double());
      else
        fmt::print("  block flow (Darnell-Mol)  {}\n", b.at("message").as_string());
    }
  }
  fmt::print("  drive power               {:.4g}{} W\n", s.at("drive_power_W").as_double(),
             pm(s, "drive_power_std_error_W"));
  if (s.contains("heat") && s.contains("heat_mode")) print_feed_heat(s);
  if (s.contains("heat") && !s.contains("heat_mode")) {
    const auto& h = s.at("heat");
    fmt::print("  granule temperature       mean {:.4g} degC (min {:.4g}, max {:.4g})\n",
               h.at("granule_T_mean_degC").as_double(), h.at("granule_T_min_degC").as_double(),
               h.at("granule_T_max_degC").as_double());
    fmt::print(
        "  friction heat             {:.4g} J to the granules, {:.4g} J to held walls; stored {:.4g} J "
        "(thermal residual {:.2e} relative)\n",
        h.at("friction_heat_to_granules_J").as_double(), h.at("friction_heat_to_walls_J").as_double(),
        h.at("stored_change_J").as_double(), h.at("energy_residual_rel").as_double());
  }
  fmt::print("  dissipation by partner   ");
  for (const auto& [k, v] : s.at("power_by_partner_W").as_object())
    fmt::print(" {} {:.4g} W,", k, v.as_double());
  fmt::print("\n  dissipation by mechanism ");
  for (const auto& [k, v] : s.at("power_by_mechanism_W").as_object())
    fmt::print(" {} {:.4g} W,", k, v.as_double());
  const auto& l = s.at("energy_ledger_J");
  fmt::print(
      "\n  energy ledger             drive {:.5g} J = dissipated {:.5g} + dE_kin {:.3g} + dE_pot {:.3g} + "
      "dU_el {:.3g} + outlet {:.3g} + carried out {:.3g} - carried in {:.3g}; residual {:.3g} J ({:.2e} "
      "relative)\n",
      l.at("drive_work").as_double(), l.at("dissipated").as_double(), l.at("kinetic_change").as_double(),
      l.at("potential_change").as_double(), l.at("elastic_stored_change").as_double(),
      l.at("outlet_work").as_double(), l.at("carried_out").as_double(), l.at("carried_in").as_double(),
      l.at("residual").as_double(), l.at("residual_rel").as_double());
}

}  // namespace

int run_case(const RunOptions& opt) {
  const auto wall_start = std::chrono::steady_clock::now();
  // 1. The case.
  std::vector<config::Override> overrides;
  for (const auto& s : opt.sets) overrides.push_back(config::parse_override(s));
  const config::ResolvedCase c = config::load_case(opt.case_file, config::case_schema(), overrides);
  const bool feed = c.has_section("feed_run");
  if (!feed && c.has_section("screw"))
    throw ConfigError(
        opt.case_file, 0, 0, "screw", "",
        "this feed-section case has no `feed_run` section (duration, measurement window, initial "
        "fill) and no `hopper`: `granutherm check` evaluates it, `run` needs them (see "
        "docs/case-reference.md)");
  if (!feed && !c.has_section("shear_bed"))
    throw ConfigError(opt.case_file, 0, 0, "", "",
                      "this case has no scenario to simulate: add a `shear_bed` or a `feed_run` section (see "
                      "docs/case-reference.md)");

  if (!opt.restart.empty() && !feed)
    throw ConfigError(opt.case_file, 0, 0, "--restart", opt.restart.string(),
                      "restart is for feed_run cases; a shear-bed run starts afresh (docs/restart.md)");
  if (!opt.start_from.empty()) {
    if (!feed)
      throw ConfigError(opt.case_file, 0, 0, "--start-from", opt.start_from.string(),
                        "a warm start is for feed_run cases (docs/restart.md#warm-start)");
    if (!opt.restart.empty())
      throw ConfigError(opt.case_file, 0, 0, "--start-from", opt.start_from.string(),
                        "either --restart (continue a run) or --start-from (a new run from another's state)");
    std::error_code ec;
    if (std::filesystem::equivalent(opt.start_from, feed::feed_checkpoint_path(opt.out_dir), ec))
      throw ConfigError(opt.case_file, 0, 0, "--start-from", opt.start_from.string(),
                        "the checkpoint of another output folder: this run's own checkpoint.bin is replaced "
                        "as it runs (choose another -o)");
  }

  // 2. Threads and signals.
  if (opt.threads > 0) omp_set_num_threads(opt.threads);
  const int threads = omp_get_max_threads();
  install_stop_handlers();

  // 3. Output.
  io::RunMetadata meta;
  meta.version = opt.version;
  meta.case_yaml = c.yaml();
  meta.extra = {{"case_file", opt.case_file}, {"threads", static_cast<std::int64_t>(threads)}};
  // a restart checks its checkpoint first (the case must be the same), then keeps the output up to it
  std::optional<io::ResumePoint> resume;
  if (!opt.restart.empty()) resume = feed::check_feed_checkpoint(c, opt.restart);
  // A fresh run in a folder that holds an earlier run's answers: those files go first, so that a run that
  // fails (or is killed) never leaves the earlier summary or checkpoint looking like its own.
  if (!resume)
    for (const char* f : {"summary.json", "outlet_granules.csv", "checkpoint.bin", "channel_temperature.csv",
                          "barrel_temperature.csv", "bridge_history.csv"})
      std::filesystem::remove(opt.out_dir / f);
  io::RunOutput out(io::RunOutputOptions{.directory = opt.out_dir, .resume = resume}, meta);

  // 4. The scenario.
  Progress progress(feed ? feed::feed_run_duration(c) : shear_bed::shear_bed_duration(c),
                    c.si("output.thermo_interval"));
  io::Json result;
  try {
    result = feed ? feed::run_feed_section(
                        c, out, opt.quiet ? nullptr : &progress, nullptr,
                        feed::FeedCheckpoints{.restart_from = opt.restart, .start_from = opt.start_from})
                  : shear_bed::run_shear_bed(c, out, opt.quiet ? nullptr : &progress);
  } catch (const Interrupted&) {
    out.close();
    fmt::print(
        stderr, "\ninterrupted by signal {}: output flushed to {}{}\n", stop_signal(), opt.out_dir.string(),
        feed ? fmt::format("; continue with --restart {}", feed::feed_checkpoint_path(opt.out_dir).string())
             : std::string());
    return kExitInterrupted;
  } catch (const SimulationError& e) {
    out.close();
    fmt::print(stderr, "\nerror: {}\noutput written so far is kept in {}\n", e.what(), opt.out_dir.string());
    if (feed && std::filesystem::exists(feed::feed_checkpoint_path(opt.out_dir)))
      fmt::print(stderr, "the last checkpoint before the failure: {}\n",
                 feed::feed_checkpoint_path(opt.out_dir).string());
    return kExitSimulationFailed;
  }
  out.close();
  if (!opt.quiet) progress.finish("run complete");

  // 5. summary.json: the contract's head keys first, then the scenario's answers.
  io::Json s = io::Json::object();
  s["case"] = c.text("case.name");
  s["version"] = opt.version;
  s["threads"] = static_cast<std::int64_t>(threads);
  s["wall_time_s"] = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  for (const auto& [k, v] : result.as_object()) s[k] = v;
  io::write_json_atomically(opt.out_dir / "summary.json", s);
  print_answers(s);
  fmt::print(
      "\noutput: {}/run.h5, run.xmf (ParaView), summary.json{}\n", opt.out_dir.string(),
      feed ? std::string(", outlet_granules.csv") +
                 (c.has_section("heat") ? ", channel_temperature.csv" : "") +
                 (c.has_section("heat") && c.text("heat.mode") == "bridged" ? ", bridge_history.csv" : "")
           : std::string());
  return kExitOk;
}

}  // namespace gt::app
