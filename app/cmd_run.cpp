// SPDX-License-Identifier: MIT
// `granutherm run CASE.yaml [-o OUT] [-j THREADS] [--restart CHECKPOINT | --start-from CHECKPOINT]
// [--set key=value ...]`
#include "commands.hpp"
#include "run_case.hpp"

namespace gt::app {

void register_run(CLI::App& app, Action& action) {
  auto opt = std::make_shared<app::RunOptions>();
  auto* cmd = app.add_subcommand("run", "run a case: granular dynamics (and heat), output, summary.json");
  cmd->add_option("case", opt->case_file, "case file (YAML)")->required();
  cmd->add_option("-o,--output", opt->out_dir,
                  "output folder (created; a previous run's files are replaced)");
  cmd->add_option("-j,--threads", opt->threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 4096));
  cmd->add_option("--restart", opt->restart,
                  "continue the run of this checkpoint (OUT/checkpoint.bin of a feed_run case; same case, "
                  "feed_run.duration may be longer; docs/restart.md)");
  cmd->add_option(
         "--start-from", opt->start_from,
         "warm start: begin from the granules of this checkpoint of another run of the same machine, "
         "at this case's operating point (speed, back pressure, frictions, heat; docs/restart.md#warm-"
         "start)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--set", opt->sets, "override a key: --set key.path=value (same validation)");
  cmd->add_flag("-q,--quiet", opt->quiet, "no progress lines");
  cmd->callback([&action, opt] {
    action = [opt] {
      opt->version = version_short();
      return app::run_case(*opt);
    };
  });
}

}  // namespace gt::app
