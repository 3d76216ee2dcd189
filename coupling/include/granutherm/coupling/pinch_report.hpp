// SPDX-License-Identifier: MIT
// The run's pinches (dem/guards.hpp) for summary.json: how many contact-steps, the largest and where, by
// surface and along the box's axis, and the share of the run's dissipation they carried.
#pragma once

#include "granutherm/dem/system.hpp"
#include "granutherm/io/json.hpp"

namespace gt::coupling {

/// summary.json's `pinches` block, over the whole run (since the first step, across restarts). The
/// surface of class 0 is "granule-granule", of wall w its name (barrel, flight, hopper_edge, ...).
io::Json pinches_json(const dem::System& sys);

}  // namespace gt::coupling
