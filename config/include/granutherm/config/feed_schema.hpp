// SPDX-License-Identifier: MIT
// Schema of the feed-section sections of a case: the screw, the barrel with its hopper opening and
// optional grooves, the outlet's back pressure, and the block-flow baseline's assumptions.
#pragma once

#include <memory>

#include "granutherm/config/schema.hpp"

namespace gt::config {

std::shared_ptr<Schema> screw_section();
std::shared_ptr<Schema> barrel_section();
std::shared_ptr<Schema> outlet_section();
std::shared_ptr<Schema> block_flow_section();
std::shared_ptr<Schema> hopper_section();
std::shared_ptr<Schema> feed_run_section();
std::shared_ptr<Schema> feed_numerics_section();

class ResolvedCase;
/// Cross-checks of the feed sections (clearance below the smallest granule radius, materials and pairs, the
/// fit of the granules: feed_fit.hpp).
void check_feed(const ResolvedCase& c, const std::string& section);

}  // namespace gt::config
