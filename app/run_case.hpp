// SPDX-License-Identifier: MIT
// `granutherm run`: read the case, pick its scenario, run it with output and progress, write
// summary.json. Exit codes of docs/design.md#exit-codes: 0 ok, 2 bad input, 3 simulation failed (output so
// far kept, with the last periodic checkpoint), 130 interrupted (output flushed, checkpoint written).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace gt::app {

struct RunOptions {
  std::string case_file;
  std::filesystem::path out_dir = "out";
  int threads = 0;                   ///< 0: OpenMP's default (all cores)
  std::vector<std::string> sets;     ///< --set key.path=value
  std::filesystem::path restart;     ///< --restart CHECKPOINT (feed_run cases; empty: a fresh run)
  std::filesystem::path start_from;  ///< --start-from CHECKPOINT: a warm start (feed_run cases)
  std::string version;               ///< "0.1.0+abc123", for the outputs
  bool quiet = false;                ///< no progress lines
};

/// Runs the case; returns the process exit code. Bad input throws gt::ConfigError (exit 2 in the CLI).
int run_case(const RunOptions& options);

}  // namespace gt::app
