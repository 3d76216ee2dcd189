// SPDX-License-Identifier: MIT
// `granutherm bench NAME [-j THREADS] [--steps N]`: the shared benchmark cases (../shared/bench), the test
// stand from its fill (b2) and from a filled, pressurised state (b3 --start RUN).
// Last line: "NAME: P particles, S steps, T threads, R particle-steps/s" (docs/design.md#bench-line).
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "granutherm/bench/b1.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/feed/run.hpp"
#include "granutherm/io/error.hpp"
#include "granutherm/io/h5.hpp"
#include "granutherm/io/run_output.hpp"

#include <omp.h>

#include <unistd.h>
#include <filesystem>

#include <fmt/format.h>

namespace gt::app {

namespace {
// B2: the feed-section test stand for a fixed number of steps (warm-up untimed), output to a scratch folder.
// law_given: --law was given (contact.normal_law of the case is replaced; else the case's own law).
int run_b2(const bench::B1Options& o, bool law_given) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const std::string file = std::string(GT_SOURCE_DIR) + "/cases/test_stand_30mm.yaml";
  // B2 is defined on the stand with the zone outlet and the loose channel fill (bench/b2/README.md), whatever
  // the case's defaults for runs
  std::vector<config::Override> sets{config::parse_override("output.frame_interval=1000 s"),
                                     config::parse_override("outlet.back_pressure_by=zone"),
                                     config::parse_override("feed_run.initial_fill=channel"),
                                     config::parse_override("feed_run.until=duration")};
  if (law_given) sets.push_back(config::parse_override("contact.normal_law=" + o.law));
  const config::ResolvedCase c = config::load_case(file, config::case_schema(), sets);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("granutherm_b2_" + std::to_string(getpid()));
  dem::StepProfile profile;
  feed::StepBudget budget{.warmup = o.warmup, .steps = o.steps, .profile = o.profile ? &profile : nullptr};
  {
    io::RunOutput out(io::RunOutputOptions{.directory = dir}, io::RunMetadata{});
    feed::run_feed_section(c, out, nullptr, &budget);
    out.close();
  }
  std::filesystem::remove_all(dir);
  const double rate = budget.particle_steps / budget.timed_wall_s;
  const double particles = budget.particle_steps / static_cast<double>(o.steps);
  fmt::print("b2: test stand {} ({} contacts), timed {:.3f} s, mean {:.0f} granules\n", file,
             c.text("contact.normal_law"), budget.timed_wall_s, particles);
  if (o.profile) bench::print_profile("b2", profile, budget.timed_wall_s, 0.0, std::cout);
  fmt::print("b2: {:.0f} particles, {} steps, {} threads, {:.4g} particle-steps/s\n", particles, o.steps,
             omp_get_max_threads(), rate);
  return kExitOk;
}

// B3's start: `start` is a feed run's output folder (its checkpoint.bin and run.h5) or its checkpoint.bin.
struct B3Start {
  std::filesystem::path checkpoint, run_h5;
};
B3Start b3_start(const std::string& start) {
  namespace fs = std::filesystem;
  const fs::path p(start);
  const fs::path dir = fs::is_directory(p) ? p : p.parent_path().empty() ? fs::path(".") : p.parent_path();
  B3Start s{.checkpoint = fs::is_directory(p) ? dir / "checkpoint.bin" : p, .run_h5 = dir / "run.h5"};
  for (const fs::path& f : {s.checkpoint, s.run_h5})
    if (!fs::is_regular_file(f))
      throw ConfigError(
          start, 0, 0, "--start", start,
          fmt::format("a `granutherm run` output folder of a feed_run case (or its checkpoint.bin) "
                      "holding checkpoint.bin and run.h5; {} is missing (bench/b3/prepare_b3.sh "
                      "makes the test stand's)",
                      f.string()));
  return s;
}

// The resolved case of the run that wrote the start (run.h5 /meta case_yaml: the case file with its --set
// overrides and defaults), so that the restart's same-case check passes without repeating them.
config::ResolvedCase b3_case(const B3Start& s) {
  std::string yaml;
  try {
    io::h5::File f(s.run_h5.string(), io::h5::File::Mode::kReadOnly);
    yaml = f.root().open_group("meta").read_string_attribute("case_yaml");
  } catch (const io::IoError& e) {
    throw ConfigError(s.run_h5.string(), 0, 0, "--start", s.run_h5.string(),
                      std::string("a run.h5 written by `granutherm run` (its /meta case_yaml): ") + e.what());
  }
  return config::load_case_text(yaml, s.run_h5.string() + ":/meta/case_yaml", config::case_schema());
}

// B3: the test stand continued from a filled, pressurised state (a checkpoint of `granutherm run`, e.g. of
// bench/b3/prepare_b3.sh) for warm-up + timed steps; the same feed-section loop as b2 (heat, sampling, time
// series, ledger), output to a scratch folder, no checkpoints. The case is the start run's own; a checkpoint
// cannot change the contact law (the System's checkpoint refuses another normal law), so `--law` only checks
// that the start was made with it.
int run_b3(const bench::B1Options& o, const std::string& start, bool law_given) {
  if (o.threads > 0) omp_set_num_threads(o.threads);
  const B3Start s = b3_start(start);
  const config::ResolvedCase c = b3_case(s);
  if (!c.has_section("feed_run"))
    throw ConfigError(start, 0, 0, "--start", start,
                      "the output of a feed_run case (its case has no feed_run)");
  const std::string law = c.text("contact.normal_law");
  if (law_given && law != o.law)
    throw ConfigError(
        start, 0, 0, "--law", o.law,
        fmt::format("the start state's own law, {}: a checkpoint cannot change the normal law, so each law "
                    "needs its own fill (bench/b3/prepare_b3.sh makes fill_hertz_mindlin and fill_hysteretic "
                    "in its cache folder)",
                    law));
  const io::ResumePoint at = feed::check_feed_checkpoint(c, s.checkpoint);
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("granutherm_b3_" + std::to_string(getpid()));
  dem::StepProfile profile;
  feed::StepBudget budget{.warmup = o.warmup, .steps = o.steps, .profile = o.profile ? &profile : nullptr};
  {
    io::RunOutput out(io::RunOutputOptions{.directory = dir}, io::RunMetadata{.case_yaml = c.yaml()});
    feed::run_feed_section(c, out, nullptr, &budget,
                           feed::FeedCheckpoints{.restart_from = s.checkpoint, .write = false});
    out.close();
  }
  std::filesystem::remove_all(dir);
  const double rate = budget.particle_steps / budget.timed_wall_s;
  const double particles = budget.particle_steps / static_cast<double>(o.steps);
  fmt::print(
      "b3: continued from {} (t = {:.6g} s, step {}; {} contacts), timed {:.3f} s, mean {:.0f} granules\n",
      s.checkpoint.string(), at.time_s, at.step + 1, law, budget.timed_wall_s, particles);
  if (o.profile) bench::print_profile("b3", profile, budget.timed_wall_s, 0.0, std::cout);
  fmt::print("b3: {:.0f} particles, {} steps, {} threads, {:.4g} particle-steps/s\n", particles, o.steps,
             omp_get_max_threads(), rate);
  return kExitOk;
}
}  // namespace

void register_bench(CLI::App& app, Action& action) {
  auto opt = std::make_shared<bench::B1Options>();
  auto name = std::make_shared<std::string>();
  auto start = std::make_shared<std::string>();
  auto* cmd = app.add_subcommand(
      "bench",
      "run a benchmark case (b1: the dense sheared bed of ../shared/bench/b1; b1-heat: "
      "the same with contact conduction from a hot bottom wall; b2: the 30 mm test stand, "
      "cases/test_stand_30mm.yaml, from its initial fill; b3: the same machine from a filled, "
      "pressurised state, --start RUN)");
  cmd->add_option("name", *name, "benchmark: b1, b1-heat, b2 or b3")
      ->required()
      ->check(CLI::IsMember({"b1", "b1-heat", "b2", "b3"}));
  cmd->add_option("-j,--threads", opt->threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  CLI::Option* steps = cmd->add_option("--steps", opt->steps, "timed steps (default 20000; b3: 2000)")
                           ->check(CLI::Range(1LL, 1000000000LL));
  cmd->add_option("--warmup", opt->warmup, "untimed steps before (default 200)")
      ->check(CLI::Range(0LL, 1000000000LL));
  CLI::Option* law = cmd->add_option("--law", opt->law,
                                     "contact law: hertz_mindlin (B1's) or hysteretic (b2: the case's law; "
                                     "b3: checked against the start's)")
                         ->check(CLI::IsMember({"hertz_mindlin", "hysteretic"}));
  cmd->add_option("--generate", opt->generate,
                  "a B1-like bed of about N spheres instead of the B1 start state")
      ->check(CLI::Range(0LL, 100000000LL));
  cmd->add_option("--start-state", opt->start_state,
                  "LIGGGHTS text dump to start from (default bench/b1/start_state.dump)");
  cmd->add_option(
      "--start", *start,
      "b3: a `granutherm run` output folder of a feed_run case, or its checkpoint.bin, to continue "
      "from (bench/b3/prepare_b3.sh makes the test stand's)");
  cmd->add_flag("--profile", opt->profile,
                "also print the wall time of each part of the timed steps (pair pass, gather, ...)");
  cmd->callback([&action, opt, name, start, law, steps] {  // name, start: keep the option targets alive
    // a benchmark times the thread count it is given (no fall-back to one thread: thread_choice.hpp)
    setenv("GT_FIXED_THREADS", "1", 1);
    if (*name == "b3") {
      if (steps->count() == 0) opt->steps = 2000;
      const bool law_given = law->count() > 0;
      action = [opt, start, law_given] {
        if (start->empty())
          throw ConfigError("granutherm bench b3", 0, 0, "--start", "",
                            "a start state: a `granutherm run` output folder or its checkpoint.bin "
                            "(bench/b3/prepare_b3.sh)");
        return run_b3(*opt, *start, law_given);
      };
      return;
    }
    if (!start->empty()) {
      action = [name, start]() -> int {
        throw ConfigError("granutherm bench " + *name, 0, 0, "--start", *start, "only with b3");
      };
      return;
    }
    if (*name == "b2") {
      const bool law_given = law->count() > 0;
      action = [opt, law_given] { return run_b2(*opt, law_given); };
      return;
    }
    opt->heat = *name == "b1-heat";
    action = [opt] {
      const bench::B1Result r = bench::run_b1(*opt);
      bench::print(r, std::cout);
      return kExitOk;
    };
  });
}

}  // namespace gt::app
