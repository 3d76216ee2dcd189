// SPDX-License-Identifier: MIT
// Test helper: a feed run's summary.json as text without what may differ between a straight run and a
// continued (restarted or warm-started) one: the wall time, speed and thread count, the heat integrator's
// counters (a restart builds a fresh CVODES instance), and for an extended run the torque's halves test
// (its bins so far are re-binned, docs/restart.md).
#pragma once

#include <algorithm>
#include <filesystem>
#include <string>

#include "granutherm/io/json.hpp"

namespace gt::test {

inline std::string comparable_summary(const std::filesystem::path& out, bool extended) {
  gt::io::Json s = gt::io::read_json_file(out / "summary.json");
  auto erase_if = [](gt::io::Json& j, auto pred) {
    auto& o = j.as_object();
    o.erase(std::remove_if(o.begin(), o.end(), pred), o.end());
  };
  erase_if(s, [](const auto& kv) { return kv.first == "wall_time_s" || kv.first == "threads"; });
  if (s.contains("heat")) erase_if(s["heat"], [](const auto& kv) { return kv.first == "integrator"; });
  erase_if(s["feed_section"], [&](const auto& kv) {
    return kv.first == "dem_particle_steps_per_s" || (extended && kv.first == "torque_stationarity_Nm");
  });
  return s.dump();
}

}  // namespace gt::test
