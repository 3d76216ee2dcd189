// SPDX-License-Identifier: MIT
// What the parts of gt::dem::System share (system.cpp, system_neighbors.cpp, system_forces.cpp,
// system_checkpoint.cpp): slot codes, the plane distance, the per-thread accumulator layout of a force
// pass, and the inline routines of the contact ledger that the pair pass and the wall pass both use.
#pragma once

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "granutherm/dem/hooks.hpp"
#include "granutherm/dem/system.hpp"

namespace gt::dem::detail {

constexpr uint8_t kNoShift = 13;     // periodic image code of (0,0,0)
constexpr uint8_t kNoSurface = 255;  // wall slot of a plane/cylinder wall (no analytic surface)
constexpr int kParallelMin = 128;    // below this many particles, loops run serially (fork/join costs more)
// Work blocks of a force pass: fixed slot and particle counts, so that the ledger's sums (per block, then
// over the blocks in order) have the same bits at any thread count and any schedule of the blocks.
constexpr size_t kPairBlock = 256;  // pair slots
constexpr size_t kWallBlock = 64;   // wall slots (an analytic wall query costs several pair contacts)
constexpr int kParticleBlock = 64;  // particles: drift, gather, force hooks, second half kick

// Index of the occ-th result with surface `surf` in hits, or -1.
inline int find_surface(const SurfaceHits& hits, uint8_t surf, uint8_t occ) {
  int seen = 0;
  for (int k = 0; k < hits.size; ++k)
    if (hits.items[k].surface == surf && seen++ == occ) return k;
  return -1;
}

// Signed distance of x from a plane wall; +infinity where a masked plane does not act (Wall::Mask).
inline double plane_distance(const Wall& W, const Vec3& x) {
  const double d = dot(x - W.point, W.normal);
  if (W.mask.outside_radius > 0.0) {
    const Vec3 foot = x - d * W.normal;
    const double r = W.mask.outside_radius;
    if (!(foot.y > 0.0 && foot.x * foot.x + foot.y * foot.y > r * r) || x.z > W.mask.max_z ||
        std::abs(foot.x) > W.mask.max_abs_x)
      return std::numeric_limits<double>::infinity();
  }
  return d;
}

// The clock of a StepProfile (step_profile.hpp): the time since its last mark goes to `part`. Nothing
// without a profile.
inline void lap(StepProfile* p, double StepProfile::*part) {
  if (!p) return;
  const auto now = std::chrono::steady_clock::now();
  p->*part += std::chrono::duration<double>(now - p->mark).count();
  p->mark = now;
}

template <class T>
void permute(std::vector<T>& v, const std::vector<int>& order) {
  std::vector<T> out(order.size());
  for (size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

// Per-thread accumulator block of a force pass, padded to its own cache lines.
struct AccLayout {
  int ncls = 1, nwalls = 0, nhooks = 0;
  int diss(int cls, int mech) const { return cls * kNumMechanisms + mech; }
  int drive(int w) const { return ncls * kNumMechanisms + w; }
  int elastic() const { return ncls * kNumMechanisms + nwalls; }
  int kinetic() const { return elastic() + 1; }
  int rotational() const { return elastic() + 2; }
  int potential() const { return elastic() + 3; }
  int touching() const { return elastic() + 4; }
  int hook(int h) const { return elastic() + 5 + h * ForceHook::kSums; }  // ForceHook::apply's sums
  int pinch(int cls) const { return hook(nhooks) + cls; }  // dissipated in pinches (guards.hpp)
  int stride() const { return (pinch(ncls) + 7) / 8 * 8 + 8; }
};

// A failure a thread saw (checked after the parallel region; never thrown inside it). `index` is the slot
// (pair or wall) or the particle (not finite): the lowest index of the first kind in pass order is
// reported, as a serial pass would.
enum class FailureKind { none, overlap_pair, overlap_wall, not_finite };
constexpr int kFailureKinds = 3;
struct Failure {
  FailureKind kind = FailureKind::none;
  int particle = -1, other = -1;
  double value = 0.0;
  long long index = std::numeric_limits<long long>::max();
};

// The work blocks of a force pass (the sizes above): pair blocks, then wall blocks, then particle
// blocks, each with its own block of ledger sums in `acc`.
struct ForceBlocks {
  int pair = 0, wall = 0, particle = 0;
  std::vector<size_t> wall_start;       // first slot of each wall block, and the end
  std::vector<int> pair_cut, wall_cut;  // each thread's first pair / wall block, and the end
  int total() const { return pair + wall + particle; }
};

// The constants of one force pass.
struct ForcePass {
  bool setup = false;  // the setup pass of the first step: forces of the initial state, no kick, no history
  double dt = 0.0;
  double half = 0.0;   // kick factor dt/2 (0 in the setup pass)
  StepParams law;      // kappa, history increment time, dt
  double ovl = 0.0;    // overlap / radius that stops the run
  double pinch = 0.0;  // overlap / radius above which a contact-step is a pinch
  double watch = 0.0;  // below it neither counts nor fails
  Vec3 g;
  AccLayout L;
  double phase = 0.0;  // of the analytic walls
  // the largest displacement of an analytic surface point since the last pass (inf: none before) [m]
  double surface_move = std::numeric_limits<double>::infinity();
  int groups = 1;     // the analytic walls' surface groups
  bool avx2 = false;  // the pair pass's lane kernel: the AVX2 build (else SSE2; the same bits)
};

// What one thread of a force pass keeps: the ledger sums of the block it is working on (A, set per block),
// its first failure of each kind, its pinches and the analytic-wall contacts it found without a slot.
struct ThreadSums {
  double* A = nullptr;
  std::array<Failure, kFailureKinds> failure;
  std::vector<PinchEvent> pinches;  // empty (no allocation) in a pass without any
  long long missed = 0;

  void fail(FailureKind kind, long long index, int a, int b, double value) {
    Failure& f = failure[static_cast<int>(kind) - 1];
    if (index < f.index) f = {kind, a, b, value, index};
  }
  // an overlap above the watch level (rare: the branch costs nothing in the common case); class cls
  // (0 pairs, 1 + w wall w), b the partner (-1 for a wall). Returns whether it is a pinch (its dissipation
  // then goes to the block's pinch sum of the class).
  bool watch_overlap(const ForcePass& fp, double delta, double rmin, int cls, long long slot, int a, int b) {
    if (delta > fp.ovl * rmin)
      fail(cls == 0 ? FailureKind::overlap_pair : FailureKind::overlap_wall, slot, a, cls == 0 ? b : cls - 1,
           delta);
    if (!(delta > fp.pinch * rmin) || fp.setup) return false;
    pinches.push_back({.cls = cls, .slot = slot, .a = a, .b = b, .fraction = delta / rmin});
    return true;
  }
};

// The ledger of one contact over one step (system.hpp): from the trapezoid work of the contact force on
// its two partners, W (all of it), W_n (its normal part) and W_r (its rolling part), and the change of the
// stored elastic energy, the dissipation by mechanism: normal D_n, tangential D_t, rolling D_r.
struct ContactDissipation {
  double normal = 0.0, tangential = 0.0, rolling = 0.0;
  double total() const { return normal + tangential + rolling; }
};

// A contact that was touching and has separated: the last trapezoid half of its work (the new force is
// 0), and its stored energy (normal u_n, total u_el) all dissipated. W is the pass's work on the partners
// with the old force and moments, F_old the old force, en the normal, vr the relative velocity, roll_old
// the old rolling moment and wrel the relative angular velocity.
inline ContactDissipation separated(double dt, double W, const Vec3& F_old, const Vec3& en, const Vec3& vr,
                                    const Vec3& roll_old, const Vec3& wrel, double un_old, double uel_old) {
  const double Wn = 0.5 * dt * dot(F_old, en) * dot(vr, en);
  const double Wr = 0.5 * dt * dot(roll_old, wrel);
  return {-Wn + un_old, -(W - Wn - Wr) + (uel_old - un_old), -Wr};
}

// A touching contact: the trapezoid work with the old and new force (normal magnitude fn, moment mroll)
// and the change of the stored energy (un, ut, ur new; un_old, uel_old, ur_old before the step).
inline ContactDissipation touched(double dt, double W, const Vec3& F_old, double fn, const Vec3& en,
                                  const Vec3& vr, const Vec3& roll_sum, const Vec3& wrel, double un,
                                  double ut, double ur, double un_old, double uel_old, double ur_old) {
  const double Wn = 0.5 * dt * (dot(F_old, en) + fn) * dot(vr, en);
  const double Wr = 0.5 * dt * dot(roll_sum, wrel);
  return {-Wn - (un - un_old), -(W - Wn - Wr) - (ut - (uel_old - un_old - ur_old)), -Wr - (ur - ur_old)};
}

}  // namespace gt::dem::detail
