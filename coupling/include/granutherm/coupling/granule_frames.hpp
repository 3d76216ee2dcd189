// SPDX-License-Identifier: MIT
// One output frame of the granules: positions, radii, ids, velocities, temperatures (with heat), and for
// multi-sphere bodies their body index and orientation plus one row per body.
#pragma once

#include <span>

#include "granutherm/dem/system.hpp"
#include "granutherm/io/run_output.hpp"

namespace gt::coupling {

class BedHeat;

/// One row per sphere; multi-sphere bodies add `body_id` (-1 for a free sphere) and the body's orientation
/// quaternion (w, x, y, z; body frame -> world) on each of its spheres. `heat` may be null.
void write_granule_frame(io::RunOutput& out, const dem::System& sys, const BedHeat* heat);
/// The same with the temperature [K] of each sphere given (empty: no temperature field).
void write_granule_frame(io::RunOutput& out, const dem::System& sys, std::span<const double> temperature);

}  // namespace gt::coupling
