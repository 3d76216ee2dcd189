// SPDX-License-Identifier: MIT
// The feed-section run's checkpoint file, OUT/checkpoint.bin (docs/restart.md): the case's fingerprint, the
// System, the two samplers and the FeedState, written atomically and read back onto the fresh set-up of the
// same case. feed/src/checkpoint.cpp also defines feed/run.hpp's feed_checkpoint_path and
// check_feed_checkpoint. The layout is documented at kFeedVersion in feed/src/checkpoint.cpp.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "granutherm/common/error.hpp"
#include "granutherm/config/case.hpp"
#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/feed/state.hpp"

namespace gt::coupling {
class FeedHeat;  // coupling/feed_heat.hpp
}  // namespace gt::coupling

namespace gt::feed {

using coupling::FeedHeat;

/// Writes `file` (replacing it atomically): the header with the case's fingerprint, the step, the time and
/// the OpenMP thread count; the System; the samplers `sizes` and `places`; the FeedState; the heat (a run
/// with heat, else nullptr).
void write_feed_checkpoint(const std::filesystem::path& file, const config::ResolvedCase& c,
                           const dem::System& sys, const dem::NormalSampler& sizes,
                           const dem::NormalSampler& places, const FeedState& st, FeedHeat* heat);

/// A checkpoint restored onto the fresh set-up of the same case.
struct FeedCheckpoint {
  std::optional<dem::System> sys;
  dem::NormalSampler sizes, places;
  FeedState state;
};

/// Reads `file` of write_feed_checkpoint for a restart of case `c`: the System is restored onto a copy of
/// `fresh` (set-up steps 1-5 of a fresh run of the same case, feed/src/run.cpp), the samplers onto copies of
/// `sizes` and `places`. The state must fit `fresh_state` (its segment and stationarity-bin counts); it is
/// re-binned for a measurement window [t_measure, t_end] other than its own. Warns on stderr when the
/// checkpoint was written with another thread count. Throws ConfigError (bad_checkpoint) for a file that is
/// no feed checkpoint of this case and build; nothing of the run but `heat` is changed then (the run stops).
/// `heat`: a run with heat, its FeedHeat fresh from the case, restored in place; else nullptr.
/// `measure_after` and `duration`: the case's, counted from the state's time origin (a warm start's).
FeedCheckpoint read_feed_checkpoint(const std::filesystem::path& file, const config::ResolvedCase& c,
                                    const dem::System& fresh, const dem::NormalSampler& sizes,
                                    const dem::NormalSampler& places, const FeedState& fresh_state,
                                    double measure_after, double duration, FeedHeat* heat);

/// Reads `file` of write_feed_checkpoint for a warm start of case `c` (--start-from, docs/restart.md#warm-
/// start): the same machine (the keys warm_start_may_change leaves out must agree), another operating point.
/// The System is restored onto a copy of `fresh` keeping `fresh`'s operating point
/// (dem::System::Restore::operating_point), the samplers continue, the FeedState is the old run's (the
/// caller makes the new run's from it); the old run's heat is not read. ConfigError naming --start-from
/// otherwise.
FeedCheckpoint read_warm_start(const std::filesystem::path& file, const config::ResolvedCase& c,
                               const dem::System& fresh, const dem::NormalSampler& sizes,
                               const dem::NormalSampler& places);

/// The ConfigError of a --restart (or --start-from) file that cannot be used, and why.
ConfigError bad_checkpoint(const std::filesystem::path& path, const std::string& why,
                           const char* option = "--restart");

}  // namespace gt::feed
