// SPDX-License-Identifier: MIT
// Which case keys a restart and a warm start may change (config/restart_keys.hpp).
#include "granutherm/config/restart_keys.hpp"

#include <algorithm>

namespace gt::config {

bool restart_may_change(const std::string& path) {
  return std::find(kRestartMayChange.begin(), kRestartMayChange.end(), path) != kRestartMayChange.end();
}

bool added_with_the_old_behaviour_as_default(const std::string& path) {
  return std::find(kAddedWithTheOldBehaviourAsDefault.begin(), kAddedWithTheOldBehaviourAsDefault.end(),
                   path) != kAddedWithTheOldBehaviourAsDefault.end();
}

bool warm_start_may_change(const std::string& path) {
  auto starts = [&](std::string_view p) { return path.rfind(p, 0) == 0; };
  if (restart_may_change(path)) return true;
  if (path == "screw.speed" || path == "outlet.back_pressure" || path == "outlet.zone_force") return true;
  if (starts("interactions[")) return path.size() < 8 || path.substr(path.size() - 8) != ".between";
  if (path.find(".thermal") != std::string::npos) return true;  // materials' thermal properties
  for (std::string_view p : {"heat", "feed_run.", "output.", "case.", "block_flow.", "numerics.seed",
                             "numerics.feed.pressure_ramp_time", "numerics.feed.sample_interval",
                             "numerics.feed.stationarity_bins", "numerics.feed.segments_per_lead",
                             "numerics.feed.zone_release_speed", "numerics.feed.zone_full_solid_fraction"})
    if (starts(p)) return true;
  return false;
}

}  // namespace gt::config
