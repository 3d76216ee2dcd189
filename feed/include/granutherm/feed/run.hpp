// SPDX-License-Identifier: MIT
// The feed-section scenario (`feed_run` cases): the rotating screw in its barrel, the flood-fed hopper,
// the back-pressure zone at the outlet, and the answers of docs/design.md#answers that the DEM gives
// (throughput, torque and drive power, the dissipation split by partner, mechanism and axial segment, the
// seed paper's estimator, residence times, fill and barrel stress profiles, the machine's energy ledger).
#pragma once

#include <filesystem>

#include "granutherm/common/progress.hpp"
#include "granutherm/config/case.hpp"
#include "granutherm/dem/step_profile.hpp"
#include "granutherm/io/json.hpp"
#include "granutherm/io/run_output.hpp"

namespace gt::feed {

double feed_run_duration(const config::ResolvedCase& c);

/// A fixed number of steps instead of feed_run.duration (`granutherm bench b2`): `warmup` untimed steps,
/// then `steps` timed ones; the run fills in the wall time and the particle-steps of the timed part.
struct StepBudget {
  long long warmup = 0, steps = 0;
  double timed_wall_s = 0.0, particle_steps = 0.0;
  /// if set, the wall time of the timed steps' parts goes there (System::set_step_profile)
  dem::StepProfile* profile = nullptr;
};

/// Checkpoints of a feed-section run (docs/restart.md). `restart_from`: continue the run of this checkpoint
/// (written by a run of the same case, feed_run.duration and numerics.checkpoint_interval aside); `write`:
/// write OUT/checkpoint.bin every numerics.checkpoint_interval, at the end and on SIGINT/SIGTERM.
struct FeedCheckpoints {
  std::filesystem::path restart_from{};
  bool write = true;
  /// a warm start (docs/restart.md#warm-start): the granular state of this checkpoint of another run of the
  /// same machine, at this case's operating point; the run's clocks count from the state's time
  std::filesystem::path start_from{};
};

/// The checkpoint file a run writes in its output folder.
std::filesystem::path feed_checkpoint_path(const std::filesystem::path& out_dir);

/// Checks that `path` is a feed-section checkpoint (this build's format) of the case `c` (ConfigError
/// naming the file, or the first key that differs) and returns where its run stands, for
/// io::RunOutputOptions::resume: the frames it wrote have steps below the checkpoint's step, its
/// time-series rows times up to the checkpoint's time.
io::ResumePoint check_feed_checkpoint(const config::ResolvedCase& c, const std::filesystem::path& path);

/// Runs the case; returns the summary.json keys of the scenario. Throws SimulationError (diagnosis) or
/// Interrupted (SIGINT/SIGTERM, after writing the checkpoint); the output written so far stays valid.
/// A checkpoint of another case throws ConfigError naming the first key that differs.
io::Json run_feed_section(const config::ResolvedCase& c, io::RunOutput& out, Progress* progress,
                          StepBudget* budget = nullptr, const FeedCheckpoints& checkpoints = {});

}  // namespace gt::feed
