// SPDX-License-Identifier: MIT
// Which case keys a restart and a warm start of a feed run may change (docs/restart.md): the feed checkpoint
// compares every other key with the run that wrote it; the DoE runner warm-starts a point only from a point
// that differs from it in warm-start keys alone.
#pragma once

#include <array>
#include <string>
#include <string_view>

namespace gt::config {

/// The keys a restart may change, because they change no state: the run's end, how often checkpoints,
/// frames, time-series rows and progress lines are written, the guards (what stops the run, what counts as
/// a pinch: dem/guards.hpp), and when the run is stationary (feed_run.until, stationarity).
inline constexpr std::array<std::string_view, 14> kRestartMayChange = {
    "feed_run.duration",
    "feed_run.until",
    "feed_run.stationarity.revolutions",
    "feed_run.stationarity.holdup_change",
    "feed_run.stationarity.holdup_change_per_revolution",
    "feed_run.stationarity.throughput_std_error",
    "feed_run.stationarity.drive_power_std_error",
    "numerics.checkpoint_interval",
    "output.thermo_interval",
    "output.frame_interval",
    "output.timeseries_interval",
    "numerics.dem.max_overlap_fraction",
    "numerics.dem.pinch_overlap_fraction",
    "numerics.dem.max_energy_error"};

bool restart_may_change(const std::string& path);

/// Keys added after checkpoints were written whose default is the behaviour from before they existed: a
/// checkpoint that lacks one continues when the case leaves it at its default (a stated value, or an older
/// build's checkpoint against another value, is still refused).
inline constexpr std::array<std::string_view, 1> kAddedWithTheOldBehaviourAsDefault = {
    "contact.hysteretic_loading"};  // edem, K1 = 5 R* Y: the only law before (2026-12-22)

bool added_with_the_old_behaviour_as_default(const std::string& path);

/// The keys a warm start (--start-from) may change besides those: the operating point (screw speed, back
/// pressure, the pairs' frictions and restitution), heat, what is run and written, the DoE's and the
/// baseline's settings. The machine (geometry, outlet kind, granules, materials, contact law, hopper) must
/// be the same.
bool warm_start_may_change(const std::string& path);

}  // namespace gt::config
