// SPDX-License-Identifier: MIT
// The outlet's body-force zone as a force hook (outlet_zone.hpp).
#include "granutherm/feed/outlet_zone.hpp"

#include <algorithm>
#include <stdexcept>

#include "granutherm/dem/rigid_body.hpp"

namespace gt::feed {

double OutletZoneForce::force_on(double m, double vz) const {
  // moving with the force (upstream) at v: scaled by 1 - v / release_speed
  const double dir = zone_.force_z < 0.0 ? -1.0 : 1.0;
  const double inv_release = zone_.release_speed > 0.0 ? 1.0 / zone_.release_speed : 0.0;
  const double with = dir * vz;
  const double sc = (inv_release > 0.0 && with > 0.0) ? std::max(0.0, 1.0 - with * inv_release) : 1.0;
  return sc * accel_ * m;
}

// Serial: the zone's mass and count (the same bits for any thread count), then the forces on the rigid
// bodies at their centres of mass, kept on each body's first sphere (RigidBodies::finish adds them).
void OutletZoneForce::prepare(const dem::ForceHookView& v) {
  const dem::RigidBodies& B = *v.bodies;
  double m = 0.0;
  count_ = 0;
  if (zone_.enabled()) {
    for (int p = 0; p < v.spheres; ++p)
      if (v.body[p] < 0 && in_zone(v.x[p].z)) m += v.mass[p], ++count_;
    for (int b = 0; b < B.size(); ++b)
      if (in_zone(B.position(b).z)) m += B.mass(b), ++count_;
  }
  accel_ = m > 0.0 ? zone_.force_z / std::max(m, zone_.mass_full) : 0.0;  // [N/kg]
  mass_ = m;
  body_force_ = 0.0, body_work_ = 0.0;
  if (!zone_.enabled()) return;
  for (int b = 0; b < B.size(); ++b) {
    const int first = B.sphere_index(b, 0);
    double fz = 0.0;
    const double vz = B.velocity(b).z;
    if (in_zone(B.position(b).z)) {
      fz = force_on(B.mass(b), vz);
      body_force_ += fz;
    }
    // trapezoid work over the step, as for the contacts: 1/2 (f_n + f_n+1) v_n+1/2 dt
    if (!v.setup) body_work_ += 0.5 * v.dt * (v.external_force[first].z + fz) * vz;
    v.external_force[first].z = fz;
  }
}

// The free spheres of one block: sums[0] the applied force, sums[1] the work.
void OutletZoneForce::apply(const dem::ForceHookView& v, int p0, int p1, double* sums) const {
  if (!zone_.enabled()) return;
  for (int p = p0; p < p1; ++p) {
    if (v.body[p] >= 0) continue;
    double fz = 0.0;
    if (in_zone(v.x[p].z)) {
      fz = force_on(v.mass[p], v.v[p].z);
      sums[0] += fz;
    }
    if (!v.setup) sums[1] += 0.5 * v.dt * (v.external_force[p].z + fz) * v.v[p].z;
    v.external_force[p].z = fz;
    v.force[p].z += fz;
  }
}

void OutletZoneForce::finish(const dem::ForceHookView& v, const double* sums, double& work) {
  work += sums[1];
  applied_ = sums[0];
  if (zone_.enabled() && v.bodies->size() > 0) work += body_work_, applied_ += body_force_;
}

// The zone as set for the last pass (it influences the next one) and what it measured there.
std::vector<double> OutletZoneForce::state() const {
  return {zone_.z_begin,
          zone_.z_end,
          zone_.force_z,
          zone_.mass_full,
          zone_.release_speed,
          static_cast<double>(count_),
          applied_,
          mass_};
}

void OutletZoneForce::set_state(const std::vector<double>& s) {
  if (s.size() != 8) throw std::invalid_argument("OutletZoneForce::set_state: need 8 values");
  zone_ = {.z_begin = s[0], .z_end = s[1], .force_z = s[2], .mass_full = s[3], .release_speed = s[4]};
  count_ = static_cast<long long>(s[5]), applied_ = s[6], mass_ = s[7];
}

}  // namespace gt::feed
