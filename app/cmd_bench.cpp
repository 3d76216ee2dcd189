// SPDX-License-Identifier: MIT
// `granutherm bench NAME [-j THREADS] [--steps N]`: the shared benchmark cases (../shared/bench).
// Last line: "NAME: P particles, S steps, T threads, R particle-steps/s" (docs/design.md#bench-line).
#include <cstdlib>
#include <iostream>

#include "commands.hpp"
#include "granutherm/bench/b1.hpp"
#include "granutherm/common/error.hpp"
#include "granutherm/config/case_schema.hpp"
#include "granutherm/feed/run.hpp"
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
  std::vector<config::Override> sets{config::parse_override("output.frame_interval=1000 s")};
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
}  // namespace

void register_bench(CLI::App& app, Action& action) {
  auto opt = std::make_shared<bench::B1Options>();
  auto name = std::make_shared<std::string>();
  auto* cmd =
      app.add_subcommand("bench",
                         "run a benchmark case (b1: the dense sheared bed of ../shared/bench/b1; b1-heat: "
                         "the same with contact conduction from a hot bottom wall; b2: the 30 mm test stand, "
                         "cases/test_stand_30mm.yaml, from its initial fill)");
  cmd->add_option("name", *name, "benchmark: b1, b1-heat or b2")
      ->required()
      ->check(CLI::IsMember({"b1", "b1-heat", "b2"}));
  cmd->add_option("-j,--threads", opt->threads, "OpenMP threads")->check(CLI::Range(1, 4096));
  cmd->add_option("--steps", opt->steps, "timed steps (default 20000)")->check(CLI::Range(1LL, 1000000000LL));
  cmd->add_option("--warmup", opt->warmup, "untimed steps before (default 200)")
      ->check(CLI::Range(0LL, 1000000000LL));
  CLI::Option* law = cmd->add_option("--law", opt->law,
                                     "contact law: hertz_mindlin (B1's) or hysteretic (b2: the case's law)")
                         ->check(CLI::IsMember({"hertz_mindlin", "hysteretic"}));
  cmd->add_option("--generate", opt->generate,
                  "a B1-like bed of about N spheres instead of the B1 start state")
      ->check(CLI::Range(0LL, 100000000LL));
  cmd->add_option("--start-state", opt->start_state,
                  "LIGGGHTS text dump to start from (default bench/b1/start_state.dump)");
  cmd->add_flag("--profile", opt->profile,
                "also print the wall time of each part of the timed steps (pair pass, gather, ...)");
  cmd->callback([&action, opt, name, law] {  // name: keeps the option target alive
    // a benchmark times the thread count it is given (no fall-back to one thread: thread_choice.hpp)
    setenv("GT_FIXED_THREADS", "1", 1);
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
