// SPDX-License-Identifier: MIT
// The engine's extension points: what a scenario (an extruder's feed section, a rotating drum, a shear cell)
// registers on a System instead of the System knowing it. In the spirit of LAMMPS fixes, three kinds:
//   - ForceHook: body forces after the contact forces of a step and before its second half kick (an outlet's
//     back-pressure zone, a drag field); its work is booked in EnergyLedger::hook_work;
//   - AnalyticWalls: walls given by an exact geometric query instead of a plane or cylinder (a helical screw
//     turning in its barrel); each of its surfaces belongs to one of the System's walls, whose drive work,
//     force and torque the ledger books like any other wall's;
//   - particle removal is the caller's: between two steps it removes what left (System::remove_particle,
//     remove_body), and the ledger books what the granules carried out.
// A wall with its own motion law is a Wall with a servo (system.hpp). docs/architecture.md shows the order
// in which System::step() calls each hook.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "granutherm/dem/vec3.hpp"

namespace gt::dem {

class RigidBodies;

/// What a force hook sees during a force pass: the current particle arrays (index order of this pass).
/// `force` holds each free sphere's contact forces plus gravity; a hook adds its force there and records it
/// in `external_force` (which keeps it to the next pass, for the trapezoid work). For a rigid body the hook
/// puts the force on the whole body (at its centre of mass) into external_force of the body's first sphere,
/// in prepare(); RigidBodies::finish adds it to the body.
struct ForceHookView {
  int spheres = 0;
  const Vec3* x = nullptr;
  const Vec3* v = nullptr;  ///< mid-step velocities (after the first half kick)
  const double* mass = nullptr;
  const int* body = nullptr;  ///< rigid body of the sphere, -1 for a free sphere
  Vec3* force = nullptr;
  Vec3* external_force = nullptr;
  const RigidBodies* bodies = nullptr;
  double dt = 0.0;
  bool setup = false;  ///< the setup pass of the first step: forces of the initial state, no work booked
};

/// A body force applied in every force pass. The engine calls, in this order and for each hook in the
/// order they were added: prepare() once, serially; apply() on each block of spheres (the kick's blocks of
/// fixed size, on any thread, each with its own zeroed sums); finish() once, serially, with the sums of
/// what apply() accumulated, reduced over the blocks in order (the same bits at any thread count). Work is
/// the trapezoid over the step, 1/2 (f_n + f_n+1) . v_n+1/2 dt, as for the contacts, so that the ledger
/// closes exactly.
class ForceHook {
 public:
  static constexpr int kSums = 4;  ///< per-block accumulators apply() may use
  virtual ~ForceHook() = default;
  virtual std::string name() const = 0;
  /// Serial, before the spheres' forces are final: sums over all granules, the forces on rigid bodies.
  virtual void prepare(const ForceHookView& view) = 0;
  /// The free spheres [p0, p1) of one block: add to view.force[p], record view.external_force[p], and
  /// accumulate into sums[0 .. kSums).
  virtual void apply(const ForceHookView& view, int p0, int p1, double* sums) const = 0;
  /// Serial, after the pass: `sums` reduced over the blocks in order; adds the pass's work to
  /// `work` [J] (one or more additions, in the hook's own order).
  virtual void finish(const ForceHookView& view, const double* sums, double& work) = 0;
  /// The hook's own state between two steps: the System's checkpoint writes it and, on restore, gives it
  /// back once the whole checkpoint has been read and checked. set_state throws std::invalid_argument for
  /// a state of the wrong size.
  virtual std::vector<double> state() const = 0;
  virtual void set_state(const std::vector<double>& state) = 0;
};

/// One result of an AnalyticWalls query: a surface within the skin of a sphere.
struct SurfaceHit {
  Vec3 normal;            ///< unit, from the surface into the granule side
  double distance = 0.0;  ///< signed distance of the sphere centre from the surface [m] (> 0 granule side)
  double gap = 0.0;       ///< distance - radius [m]; touching if < 0
  uint8_t surface = 0;    ///< the provider's surface id (< AnalyticWalls::kMaxSurfaces)
};

/// Fixed-capacity result list (no allocation in the hot path).
struct SurfaceHits {
  static constexpr int kCapacity = 32;
  std::array<SurfaceHit, kCapacity> items{};
  int size = 0;
};

/// Candidate wall slots of one sphere at a neighbour rebuild: (surface, occurrence) pairs, where the
/// occurrence counts the earlier results with the same surface (a surface may be met twice, the same flank
/// one turn further on).
struct SlotCandidates {
  static constexpr int kCapacity = 64;
  std::array<uint8_t, kCapacity> surface{}, occurrence{};
  int size = 0;
};

/// Walls given by an exact query (System::add_analytic_walls). The provider's surfaces belong to `partners`
/// walls that the System adds (one Wall each, Shape::analytic); a partner turns about the world z axis with
/// omega (a surface velocity, as for a cylinder wall). The phase is the provider's position parameter at a
/// time (a screw angle); the System keeps the phase of the last rebuild to trigger the next one.
class AnalyticWalls {
 public:
  static constexpr int kMaxSurfaces = 32;  ///< surface ids fit a 32-bit mask
  struct Partner {
    std::string name;
    double omega_z = 0.0;  ///< angular velocity of its surface about the world z axis [rad/s]
  };
  virtual ~AnalyticWalls() = default;
  virtual int surface_count() const = 0;
  virtual int partner_count() const = 0;
  virtual Partner partner(int k) const = 0;
  /// Partner (0 .. partner_count) that surface s belongs to.
  virtual int partner_of_surface(int s) const = 0;
  /// Phase at time t.
  virtual double phase(double time) const = 0;
  /// Largest displacement of any surface point between two phases [m] (the neighbour lists' trigger).
  virtual double displacement(double phase_a, double phase_b) const = 0;
  /// Slots a sphere needs at a rebuild: every surface within the skin, and those a contact can pass to
  /// from them before the next rebuild. Deterministic (a pure function of its arguments).
  virtual void candidates(const Vec3& x, double radius, double phase, double skin,
                          SlotCandidates& out) const = 0;
  /// Exact query: every surface within `skin` of the sphere, in the provider's fixed order.
  virtual void query(const Vec3& x, double radius, double phase, double skin, SurfaceHits& out) const = 0;
  /// Surface groups, so that the wall pass can leave out of a query the parts of the geometry it knows to
  /// be far (a lower bound of their gap from the last query, the sphere's motion and displacement()):
  /// surface s belongs to group_of_surface(s) < kMaxGroups, and query_groups() gives, for the groups whose
  /// bit is set, exactly the results query() gives for their surfaces, in the same order. A provider that
  /// does not split has one group.
  static constexpr int kMaxGroups = 4;
  virtual int group_count() const { return 1; }
  virtual int group_of_surface(int s) const {
    (void)s;
    return 0;
  }
  virtual void query_groups(const Vec3& x, double radius, double phase, double skin, uint32_t groups,
                            SurfaceHits& out) const {
    out.size = 0;
    if (groups & 1u) query(x, radius, phase, skin, out);
  }
  /// Named numbers that identify the geometry: the checkpoint stores them and refuses, naming the first
  /// that differs, a restart on another geometry.
  virtual std::vector<std::pair<std::string, double>> parameters() const = 0;
};

}  // namespace gt::dem
