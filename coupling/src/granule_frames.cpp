// SPDX-License-Identifier: MIT
#include "granutherm/coupling/granule_frames.hpp"

#include <cstdint>
#include <vector>

#include "granutherm/coupling/bed_heat.hpp"

namespace gt::coupling {

// One row per sphere; multi-sphere bodies add `body_id` (-1 for a free sphere) and the body's orientation
// quaternion (w, x, y, z; body frame -> world) on each of its spheres.
void write_granule_frame(io::RunOutput& out, const dem::System& sys, const BedHeat* heat) {
  std::vector<double> temperature;
  if (heat) {
    const auto& p = sys.particles();
    temperature.resize(p.size());
    for (size_t i = 0; i < p.size(); ++i) temperature[i] = heat->sphere_temperature_K(p, static_cast<int>(i));
  }
  write_granule_frame(out, sys, std::span<const double>(temperature));
}

void write_granule_frame(io::RunOutput& out, const dem::System& sys, std::span<const double> temperature) {
  const auto& p = sys.particles();
  const size_t n = p.size();
  const bool bodies = !sys.bodies().empty();
  std::vector<double> pos(3 * n), vel(3 * n), rad(n), orient(bodies ? 4 * n : 0);
  std::vector<std::int64_t> id(n), body(bodies ? n : 0);
  for (size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k) {
      pos[3 * i + k] = p.x[i][k];
      vel[3 * i + k] = p.v[i][k];
    }
    rad[i] = p.radius[i];
    id[i] = p.id[i];
    if (bodies) {
      const int b = p.body[i];
      body[i] = b;
      const dem::Quat q = b >= 0 ? sys.bodies().orientation(b) : dem::Quat{};
      orient[4 * i] = q.w, orient[4 * i + 1] = q.x, orient[4 * i + 2] = q.y, orient[4 * i + 3] = q.z;
    }
  }
  out.begin_frame(sys.step_count(), sys.time());
  out.set_spheres(pos, rad, id);
  out.add_field("velocity", vel, 3);
  if (!temperature.empty()) out.add_field("temperature", temperature);
  if (bodies) {
    out.add_field("body_id", body, 1);
    out.add_field("body_orientation", orient, 4);
    // and one row per body: centre of mass, orientation
    const dem::RigidBodies& rb = sys.bodies();
    const auto nb = static_cast<size_t>(rb.size());
    std::vector<double> bx(3 * nb), bq(4 * nb);
    std::vector<std::int64_t> bid(nb);
    for (size_t b = 0; b < nb; ++b) {
      const dem::Vec3 x = rb.position(static_cast<int>(b));
      const dem::Quat q = rb.orientation(static_cast<int>(b));
      bx[3 * b] = x.x, bx[3 * b + 1] = x.y, bx[3 * b + 2] = x.z;
      bq[4 * b] = q.w, bq[4 * b + 1] = q.x, bq[4 * b + 2] = q.y, bq[4 * b + 3] = q.z;
      bid[b] = static_cast<std::int64_t>(b);
    }
    out.set_bodies(bx, bid);
    out.add_field("orientation", bq, 4, io::Entity::kBodies);
  }
  out.end_frame();
}

}  // namespace gt::coupling
