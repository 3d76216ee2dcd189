// SPDX-License-Identifier: MIT
// The OUT folder of a plan: writing the points' cases and job list, reading their state, fitting the
// responses (study.hpp lists the files).
#include "granutherm/doe/study.hpp"

#include "granutherm/config/restart_keys.hpp"

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include <fmt/format.h>

#include "granutherm/blockflow/blockflow.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/feed/from_case.hpp"
#include "granutherm/io/atomic_file.hpp"

namespace gt::doe {

namespace fs = std::filesystem;
using io::Json;

namespace {

/// JSON has no NaN or infinity: those are written as null.
Json number(double v) {
  return std::isfinite(v) ? Json(v) : Json(nullptr);
}

std::string read_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

std::string coded_text(const Plan& plan, const Point& x) {
  std::vector<std::string> parts;
  for (size_t i = 0; i < x.size(); ++i)
    parts.push_back(fmt::format("{} = {:+g}", plan.factors[i].symbol, x[i]));
  return fmt::format("{}", fmt::join(parts, ", "));
}

// The block-flow baseline of one point's case (docs/physics/screw-geometry-and-block-flow.md#block-flow):
// null without a screw and a block_flow section.
Json block_flow_of(const config::ResolvedCase& c) {
  namespace bf = blockflow;
  if (!c.has_section("screw") || !c.has_section("block_flow")) return nullptr;
  const feed::FeedGeometry g = feed::read_feed_geometry(c);
  const bf::PlugModel m = feed::read_plug_model(c, g);
  const double p_in = c.si("block_flow.intake_pressure"), p_out = c.si("outlet.back_pressure");
  Json j = Json::object();
  if (p_out < p_in) {
    j["status"] = "not_evaluated";
    j["message"] = "back pressure below the intake pressure";
    return j;
  }
  const bf::StallCheck s = bf::stall_check(m, p_in, p_out, g.conveying_length_m);
  j["status"] = s.can_build ? "ok" : "stall";
  j["message"] = s.can_build ? s.message : std::string(bf::to_string(s.solution.status)) + "; " + s.message;
  if (!s.can_build) return j;
  const bf::PowerSplit p = bf::power(m, p_in, p_out, g.conveying_length_m);
  j["throughput_kg_per_h"] = number(p.mass_flow_kg_s * 3600.0);
  j["torque_Nm"] = number(p.torque_nm);
  j["drive_power_W"] = number(p.drive_w);
  j["specific_drive_power_J_per_g"] = number(p.specific_energy_j_kg * 1e-3);
  Json partner = Json::object();
  partner["barrel"] = number(p.barrel_w);
  partner["screw_root"] = number(p.root_w);
  partner["screw_flight"] = number(p.flights_w);
  j["power_by_partner_W"] = partner;
  j["pressure_work_W"] = number(p.press_w);
  return j;
}

std::string shell_quote(const std::string& s) {
  bool plain = !s.empty();
  for (char ch : s)
    plain = plain && (std::isalnum(static_cast<unsigned char>(ch)) ||
                      std::string("/._-+:,=@%").find(ch) != std::string::npos);
  if (plain) return s;
  std::string q = "'";
  for (char ch : s) q += ch == '\'' ? std::string("'\\''") : std::string(1, ch);
  return q + "'";
}

// A written case without its comment line (the resolved case itself).
std::string case_body(const std::string& text) {
  if (text.empty() || text[0] != '#') return text;
  const size_t nl = text.find('\n');
  return nl == std::string::npos ? std::string() : text.substr(nl + 1);
}

void write_text(const fs::path& p, const std::string& text, bool durable = false) {
  io::atomic_write_file(p, text, durable);
}

}  // namespace

namespace {

// plan.warm_start: each first replicate's possible start points, nearest first in coded space (ties by
// id), among the points whose overrides differ from its own in warm-start keys only.
void warm_sources(Study& s) {
  auto overrides = [](const StudyPoint& p) {
    std::map<std::string, std::string> m;
    for (const auto& o : p.overrides) m[o.path] = o.value;
    return m;
  };
  for (StudyPoint& p : s.points) {
    if (p.replicate > 0) continue;
    const auto mine = overrides(p);
    std::vector<std::pair<double, std::string>> near;
    for (const StudyPoint& q : s.points) {
      if (q.id == p.id) continue;
      const auto theirs = overrides(q);
      bool same_machine = true;
      for (const auto& [k, v] : mine)
        if (!theirs.count(k) || theirs.at(k) != v)
          same_machine = same_machine && config::warm_start_may_change(k);
      for (const auto& [k, v] : theirs)
        if (!mine.count(k)) same_machine = same_machine && config::warm_start_may_change(k);
      if (!same_machine) continue;
      double d2 = 0.0;
      for (size_t i = 0; i < p.coded.size(); ++i) d2 += (p.coded[i] - q.coded[i]) * (p.coded[i] - q.coded[i]);
      near.emplace_back(d2, q.id);
    }
    std::sort(near.begin(), near.end());
    for (const auto& [d2, id] : near) p.warm_from.push_back(id);
  }
}

}  // namespace

Study prepare_study(const Plan& plan, const fs::path& out) {
  Study s;
  s.plan = plan;
  s.out = fs::absolute(out).lexically_normal();
  s.design = build_design(plan);
  const std::string base_file = plan.base_case.string();
  config::ResolvedCase base;
  try {
    base = config::load_case(base_file, config::case_schema(), plan.base_set);
  } catch (const ConfigError& e) {
    if (plan.base_set.empty()) throw;
    throw ConfigError(plan.file, 0, 0, "plan.set", "",
                      fmt::format("the base case with these overrides is not valid: {}", e.what()));
  }
  const size_t n = s.design.points.size();
  const int width = std::max(3, static_cast<int>(std::to_string(n).size()));
  std::map<Point, int> seen;
  for (size_t r = 0; r < n; ++r) {
    StudyPoint p;
    p.id = fmt::format("{:0{}}", r + 1, width);
    p.coded = s.design.points[r];
    for (size_t i = 0; i < plan.factors.size(); ++i)
      p.physical.push_back(plan.factors[i].physical(p.coded[i]));
    p.replicate = seen[p.coded]++;
    p.overrides = plan.base_set;
    for (auto& o : point_overrides(plan, base, p.physical, p.replicate, plan.name + "_" + p.id))
      p.overrides.push_back(std::move(o));
    try {
      const config::ResolvedCase c = config::load_case(base_file, config::case_schema(), p.overrides);
      p.case_yaml = c.yaml();
      p.block_flow = block_flow_of(c);
    } catch (const ConfigError& e) {
      throw ConfigError(plan.file, 0, 0, "design", "",
                        fmt::format("design point {} ({}) does not give a valid case of {}: {}", p.id,
                                    coded_text(plan, p.coded), base_file, e.what()));
    }
    s.points.push_back(std::move(p));
  }
  if (plan.warm_start) warm_sources(s);
  return s;
}

std::string job_line(const fs::path& out, const std::string& granutherm, const std::string& id,
                     bool warm_start) {
  // a warm start: the first point of warm/ID.txt that finished (exit 0) and left its checkpoint, at run
  // time (the same line serves the local runner, GNU parallel and the Slurm array)
  const std::string from =
      warm_start ? fmt::format(
                       "src=; for c in $(cat warm/{} 2>/dev/null); do if [ \"$(cat status/$c.exit "
                       "2>/dev/null)\" = 0 ] && [ -f points/$c/checkpoint.bin ]; then "
                       "src=points/$c/checkpoint.bin; break; fi; done; ",
                       id + ".txt")
                 : std::string();
  return fmt::format(
      "cd {} && {}{} run cases/{}.yaml -o points/{} -j ${{OMP_NUM_THREADS:-1}} -q{} > logs/{}.log 2>&1; "
      "rc=$?; "
      "echo $rc > status/{}.exit; exit $rc",
      shell_quote(out.string()), from, shell_quote(granutherm), id, id,
      warm_start ? " ${src:+--start-from \"$src\"}" : "", id, id);
}

namespace {

Json design_json(const Study& s) {
  const Plan& plan = s.plan;
  Json j = Json::object();
  j["plan"] = plan.name;
  j["plan_file"] = plan.file;
  j["base_case"] = fs::absolute(plan.base_case).lexically_normal().string();
  Json d = Json::object();
  d["kind"] = to_string(plan.design.kind);
  d["description"] = s.design.description;
  Json gens = Json::array();
  for (const auto& g : s.design.generators) gens.push_back(g);
  d["generators"] = gens;
  if (s.design.resolution > 0) d["resolution"] = static_cast<std::int64_t>(s.design.resolution);
  if (plan.design.kind == DesignKind::central_composite) d["axial_distance"] = s.design.axial_distance;
  d["center_points"] = static_cast<std::int64_t>(plan.design.center_points);
  d["points"] = static_cast<std::int64_t>(s.points.size());
  j["design"] = d;
  Json factors = Json::array();
  for (const auto& f : plan.factors) {
    Json fj = Json::object();
    fj["symbol"] = f.symbol;
    fj["name"] = f.name;
    fj["label"] = f.label;
    fj["sets"] = f.key;
    fj["unit"] = f.unit;
    fj["low"] = f.low;
    fj["high"] = f.high;
    factors.push_back(fj);
  }
  j["factors"] = factors;
  Json points = Json::array();
  for (const auto& p : s.points) {
    Json pj = Json::object();
    pj["id"] = p.id;
    Json coded = Json::array(), phys = Json::object(), over = Json::object();
    for (double v : p.coded) coded.push_back(v);
    for (size_t i = 0; i < p.physical.size(); ++i) phys[plan.factors[i].symbol] = p.physical[i];
    for (const auto& o : p.overrides) over[o.path] = o.value;
    pj["coded"] = coded;
    pj["physical"] = phys;
    pj["replicate"] = static_cast<std::int64_t>(p.replicate);
    pj["case"] = "cases/" + p.id + ".yaml";
    pj["overrides"] = over;
    pj["block_flow"] = p.block_flow;
    points.push_back(pj);
  }
  j["points"] = points;
  return j;
}

std::string design_csv(const Study& s) {
  std::string t = "point";
  for (const auto& f : s.plan.factors) t += "," + f.symbol + "_coded";
  for (const auto& f : s.plan.factors)
    t += "," + f.symbol + "_" + f.name + (f.unit.empty() ? "" : "_" + f.unit);
  t += ",block_flow_drive_power_W,block_flow_throughput_kg_per_h\n";
  for (const auto& p : s.points) {
    t += p.id;
    for (double v : p.coded) t += fmt::format(",{:g}", v);
    for (double v : p.physical) t += fmt::format(",{:.8g}", v);
    const bool bf = p.block_flow.is_object() && p.block_flow.contains("drive_power_W");
    t += bf ? fmt::format(",{:.6g},{:.6g}\n", p.block_flow.at("drive_power_W").as_double(),
                          p.block_flow.at("throughput_kg_per_h").as_double())
            : std::string(",,\n");
  }
  return t;
}

std::string slurm_script(const Study& s) {
  return fmt::format(
      "#!/bin/bash\n"
      "# Slurm job array over a job list of granutherm doe (docs/doe.md). All points:\n"
      "#   sbatch {out}/slurm_array.sh\n"
      "# only those not finished (after `granutherm doe PLAN -o OUT` refreshed jobs_pending.txt):\n"
      "#   sbatch --array=1-$(wc -l < {out}/jobs_pending.txt) {out}/slurm_array.sh {out}/jobs_pending.txt\n"
      "#SBATCH --job-name={name}\n"
      "#SBATCH --array=1-{n}\n"
      "#SBATCH --cpus-per-task=4\n"
      "#SBATCH --output={out}/logs/slurm-%A_%a.out\n"
      "set -u\n"
      "jobs=${{1:-{out}/jobs.txt}}\n"
      "export OMP_NUM_THREADS=${{SLURM_CPUS_PER_TASK:-1}}\n"
      "line=$(sed -n \"${{SLURM_ARRAY_TASK_ID}}p\" \"$jobs\")\n"
      "[ -n \"$line\" ] || {{ echo \"no line $SLURM_ARRAY_TASK_ID in $jobs\" >&2; exit 2; }}\n"
      "exec /bin/sh -c \"$line\"\n",
      fmt::arg("out", s.out.string()), fmt::arg("name", s.plan.name), fmt::arg("n", s.points.size()));
}

}  // namespace

void write_study(const Study& s, const std::string& granutherm) {
  std::error_code ec;
  for (const char* d : {"cases", "points", "logs", "status"}) {
    fs::create_directories(s.out / d, ec);
    if (ec) throw io::IoError((s.out / d).string(), "cannot create the folder: " + ec.message());
  }
  // The same design may be written again (its results are kept); another design may not.
  const fs::path design_file = s.out / "design.json";
  if (fs::exists(design_file)) {
    const Json old = io::read_json_file(design_file);
    std::string why;
    if (old.at("plan").as_string() != s.plan.name)
      why = fmt::format("it holds plan '{}'", old.at("plan").as_string());
    else if (old.at("points").size() != s.points.size())
      why = fmt::format("it holds {} points, this plan has {}", old.at("points").size(), s.points.size());
    for (size_t r = 0; why.empty() && r < s.points.size(); ++r) {
      const fs::path cf = s.out / "cases" / (s.points[r].id + ".yaml");
      if (fs::exists(cf) && case_body(read_text(cf)) != s.points[r].case_yaml)
        why = fmt::format("point {}'s case differs (cases/{}.yaml)", s.points[r].id, s.points[r].id);
    }
    if (!why.empty())
      throw ConfigError(s.plan.file, 0, 0, "", "",
                        fmt::format("{} already holds another design ({}); write this plan to a new folder "
                                    "(-o) or remove the old one",
                                    s.out.string(), why));
  }
  for (const auto& p : s.points) {
    const fs::path cf = s.out / "cases" / (p.id + ".yaml");
    if (!fs::exists(cf) || case_body(read_text(cf)) != p.case_yaml)
      write_text(cf, "# " + s.plan.name + " point " + p.id + " (" + coded_text(s.plan, p.coded) +
                         "), written by granutherm doe from " + s.plan.base_case.string() + "\n" +
                         p.case_yaml);
  }
  if (s.plan.warm_start) {
    fs::create_directories(s.out / "warm", ec);
    for (const auto& p : s.points) {
      std::string ids;
      for (const auto& q : p.warm_from) ids += q + "\n";
      write_text(s.out / "warm" / (p.id + ".txt"), ids);
    }
  }
  std::string jobs;
  for (const auto& p : s.points) jobs += job_line(s.out, granutherm, p.id, s.plan.warm_start) + "\n";
  write_text(s.out / "jobs.txt", jobs);
  write_text(s.out / "plan.yaml", s.plan.yaml);
  write_text(s.out / "design.csv", design_csv(s));
  write_text(s.out / "slurm_array.sh", slurm_script(s));
  fs::permissions(s.out / "slurm_array.sh",
                  fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                  fs::perm_options::add, ec);
  io::write_json_atomically(design_file, design_json(s));
}

const char* to_string(PointState s) {
  switch (s) {
    case PointState::pending:
      return "pending";
    case PointState::finished:
      return "finished";
    case PointState::failed:
      return "failed";
  }
  return "";
}

std::vector<PointStatus> scan_status(const Study& s) {
  std::vector<PointStatus> out;
  for (const auto& p : s.points) {
    PointStatus st;
    st.id = p.id;
    const fs::path exit_file = s.out / "status" / (p.id + ".exit");
    if (fs::exists(exit_file)) {
      try {
        st.exit_code = std::stoi(read_text(exit_file));
      } catch (const std::exception&) {
        st.exit_code = -1;
      }
    }
    if (fs::exists(s.out / "points" / p.id / "summary.json"))
      st.state = PointState::finished;
    else if (st.exit_code > 0 && st.exit_code != kExitInterrupted)
      st.state = PointState::failed;  // exit 0 without a summary (output removed since): pending
    else
      st.state = PointState::pending;
    out.push_back(st);
  }
  return out;
}

void write_status(const Study& s, const std::vector<PointStatus>& status, bool retry_failed) {
  std::vector<std::string> lines;
  {
    std::ifstream in(s.out / "jobs.txt");
    for (std::string l; std::getline(in, l);) lines.push_back(l);
  }
  Json j = Json::object();
  Json failed = Json::array(), pending = Json::array(), finished = Json::array();
  std::string pending_jobs;
  for (size_t r = 0; r < status.size(); ++r) {
    const PointStatus& st = status[r];
    if (st.state == PointState::finished) finished.push_back(st.id);
    if (st.state == PointState::pending) pending.push_back(st.id);
    if (st.state == PointState::failed) {
      Json f = Json::object();
      f["id"] = st.id;
      f["exit_code"] = static_cast<std::int64_t>(st.exit_code);
      f["log"] = "logs/" + st.id + ".log";
      failed.push_back(f);
    }
    if ((st.state == PointState::pending || (retry_failed && st.state == PointState::failed)) &&
        r < lines.size())
      pending_jobs += lines[r] + "\n";
  }
  j["plan"] = s.plan.name;
  j["points"] = static_cast<std::int64_t>(status.size());
  j["finished"] = finished;
  j["failed"] = failed;
  j["pending"] = pending;
  io::write_json_atomically(s.out / "status.json", j);
  write_text(s.out / "jobs_pending.txt", pending_jobs);
}

double summary_number(const Json& summary, const std::string& path) {
  const Json* v = &summary;
  size_t start = 0;
  while (true) {
    const size_t dot = path.find('.', start);
    const std::string key = path.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    if (!v->is_object() || !v->contains(key)) throw io::IoError(path, "not in the summary");
    v = &v->at(key);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  if (!v->is_number()) throw io::IoError(path, "not a number");
  return v->as_double();
}

namespace {

void numeric_paths(const Json& j, const std::string& prefix, std::vector<std::string>& out) {
  if (!j.is_object()) return;
  for (const auto& [k, v] : j.as_object()) {
    const std::string p = prefix.empty() ? k : prefix + "." + k;
    if (v.is_number())
      out.push_back(p);
    else if (v.is_object())
      numeric_paths(v, p, out);
  }
}

std::string fit_file_name(const std::string& response) {
  std::string s;
  for (char ch : response)
    s += std::isalnum(static_cast<unsigned char>(ch)) || ch == '_' || ch == '-' ? ch : '_';
  return "fit_" + s + ".json";
}

std::string formula_text(const std::vector<Coefficient>& coefs) {
  std::string s = "y =";
  bool first = true;
  for (const auto& c : coefs) {
    const double v = c.estimate;
    const std::string mag = fmt::format("{:.6g}", first ? v : std::abs(v));
    if (first)
      s += " " + mag;
    else
      s += (v < 0 ? " - " : " + ") + mag;
    if (!c.term.is_intercept()) s += " " + c.name;
    first = false;
  }
  return s;
}

Json coefficient_table(const std::vector<Coefficient>& coefs, bool stats) {
  Json a = Json::array();
  for (const auto& c : coefs) {
    Json j = Json::object();
    j["term"] = c.name;
    j["estimate"] = number(c.estimate);
    if (stats) {
      j["std_error"] = number(c.std_error);
      j["t"] = number(c.t);
      j["p"] = number(c.p);
    }
    a.push_back(j);
  }
  return a;
}

}  // namespace

std::vector<ResponseFit> fit_study(const Study& s) {
  const Plan& plan = s.plan;
  const config::ResolvedCase& c = plan.plan;
  const std::vector<PointStatus> status = scan_status(s);
  std::vector<const StudyPoint*> done;
  std::vector<Json> summaries;
  for (size_t r = 0; r < status.size(); ++r)
    if (status[r].state == PointState::finished) {
      done.push_back(&s.points[r]);
      summaries.push_back(io::read_json_file(s.out / "points" / s.points[r].id / "summary.json"));
    }
  if (done.empty())
    c.fail("fit", fmt::format("no finished points in {} yet: run them first (granutherm doe {} -o {} --run)",
                              s.out.string(), plan.file, s.out.string()));
  const std::vector<std::string> symbols = plan.symbols();
  std::vector<Scaling> scaling;
  for (const auto& f : plan.factors) scaling.push_back({f.center(), f.half_range()});

  std::vector<ResponseFit> fits;
  const std::vector<std::string> responses = plan.all_responses();
  for (size_t ri = 0; ri < responses.size(); ++ri) {
    const std::string& resp = responses[ri];
    const std::string key = ri == 0 ? "fit.primary" : "fit.responses";
    // A point whose summary lacks the response (undefined there: no specific drive power without output,
    // docs/design.md#summary-keys: "absent, never zero") is left out of this response's fit and listed; a
    // response that no point has is a mistake in the plan.
    std::vector<Point> x;
    std::vector<double> y;
    std::vector<size_t> used;
    Json excluded = Json::array();
    for (size_t d = 0; d < done.size(); ++d) {
      try {
        y.push_back(summary_number(summaries[d], resp));
        x.push_back(done[d]->coded);
        used.push_back(d);
      } catch (const io::IoError&) {
        Json e = Json::object();
        e["point"] = done[d]->id;
        // the summary's own reason where it gives one: a "<stem>_note" whose stem begins the response's name
        // (specific_drive_power_note for specific_drive_power_J_per_g)
        std::string why = "not in its summary.json";
        if (summaries[d].is_object())
          for (const auto& [k, v] : summaries[d].as_object())
            if (k.size() > 5 && k.ends_with("_note") && resp.starts_with(k.substr(0, k.size() - 5)) &&
                v.is_string())
              why = v.as_string();
        e["why"] = why;
        excluded.push_back(e);
      }
    }
    if (used.empty()) {
      std::vector<std::string> have;
      numeric_paths(summaries.front(), "", have);
      c.fail(key,
             fmt::format("'{}' is not a number in any point's summary.json; the numbers of points/{}: {}",
                         resp, done.front()->id, fmt::join(have, ", ")));
    }
    ResponseFit rf;
    rf.response = resp;
    rf.points_used = static_cast<int>(used.size());
    try {
      rf.fit = fit_response_surface(x, y, model_terms(static_cast<int>(plan.factors.size()), plan.fit.model),
                                    symbols, FitOptions{plan.fit.backward_elimination, plan.fit.alpha});
    } catch (const std::invalid_argument& e) {
      c.fail("fit.model", fmt::format("{}: {} ({} of {} points finished, {} of them with this response)",
                                      resp, e.what(), done.size(), s.points.size(), used.size()));
    }
    const Fit& f = rf.fit;

    Json j = Json::object();
    j["response"] = resp;
    j["plan"] = plan.name;
    j["model"] = c.text("fit.model");
    j["points_used"] = static_cast<std::int64_t>(used.size());
    j["points_excluded"] = excluded;
    j["points_total"] = static_cast<std::int64_t>(s.points.size());
    j["r2"] = number(f.r2);
    j["r2_adj"] = number(f.r2_adj);
    j["r2_pred"] = number(f.r2_pred);
    j["residual_dof"] = static_cast<std::int64_t>(f.residual_dof);
    j["residual_std"] = number(f.sigma);
    j["press"] = number(f.press);
    j["coefficients"] = coefficient_table(f.coefficients, true);
    Json removed = Json::array();
    for (const auto& t : f.removed) {
      Json tj = Json::object();
      tj["term"] = t.name;
      tj["reason"] = t.reason;
      removed.push_back(tj);
    }
    j["removed_terms"] = removed;
    Json factors = Json::array();
    for (const auto& fa : plan.factors) {
      Json fj = Json::object();
      fj["symbol"] = fa.symbol;
      fj["name"] = fa.name;
      fj["label"] = fa.label;
      fj["unit"] = fa.unit;
      fj["low"] = fa.low;
      fj["high"] = fa.high;
      factors.push_back(fj);
    }
    j["factors"] = factors;
    const std::vector<Coefficient> phys = physical_coefficients(f, scaling, symbols);
    Json pj = Json::object();
    pj["formula"] = formula_text(phys);
    std::vector<std::string> legend;
    for (const auto& fa : plan.factors)
      legend.push_back(fmt::format("{} = {} [{}]", fa.symbol, fa.label, fa.unit.empty() ? "-" : fa.unit));
    pj["variables"] = fmt::format("{}", fmt::join(legend, ", "));
    pj["coefficients"] = coefficient_table(phys, false);
    j["physical"] = pj;
    // Perturbation: each factor from -1 to +1, the others at 0 (the seed's Figure 3, right).
    Json pert = Json::object();
    for (size_t i = 0; i < plan.factors.size(); ++i) {
      Json coded = Json::array(), physical = Json::array(), resp_v = Json::array();
      for (int step = -10; step <= 10; ++step) {
        Point xp(plan.factors.size(), 0.0);
        xp[i] = step / 10.0;
        coded.push_back(xp[i]);
        physical.push_back(plan.factors[i].physical(xp[i]));
        resp_v.push_back(number(f.predict(xp)));
      }
      Json fj = Json::object();
      fj["coded"] = coded;
      fj["physical"] = physical;
      fj["response"] = resp_v;
      pert[plan.factors[i].symbol] = fj;
    }
    j["perturbation"] = pert;
    // Points: observed, fitted, and the block-flow baseline beside them.
    Json pts = Json::array();
    bool any_bf = false;
    for (size_t k = 0; k < used.size(); ++k) {
      const size_t d = used[k];
      Json p = Json::object();
      p["id"] = done[d]->id;
      Json coded = Json::array();
      for (double v : done[d]->coded) coded.push_back(v);
      p["coded"] = coded;
      p["observed"] = number(y[k]);
      p["fitted"] = number(f.fitted[k]);
      p["residual"] = number(f.residuals[k]);
      p["leverage"] = number(f.leverage[k]);
      Json bf = nullptr;
      if (done[d]->block_flow.is_object()) {
        try {
          bf = number(summary_number(done[d]->block_flow, resp));
          any_bf = true;
        } catch (const io::IoError&) {
        }
      }
      p["block_flow"] = bf;
      pts.push_back(p);
    }
    j["points"] = pts;
    j["block_flow_note"] =
        any_bf ? "block_flow: the Darnell-Mol/Schneider plug model (docs/blockflow.md) at each point's case; "
                 "null "
                 "where it stalls"
               : "no block-flow baseline for this response (no screw case, no block_flow section, or not a "
                 "block-flow quantity)";
    rf.file = s.out / (ri == 0 ? std::string("fit.json") : fit_file_name(resp));
    io::write_json_atomically(rf.file, j);
    rf.json = std::move(j);
    fits.push_back(std::move(rf));
  }
  return fits;
}

}  // namespace gt::doe
