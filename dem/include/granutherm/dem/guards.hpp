// SPDX-License-Identifier: MIT
// What stops a run and what is only recorded (docs/dem.md, "Guards and pinches").
//
// A run stops for an instability, with a diagnosis (SimulationError): a NaN or infinite velocity, a
// granule leaving the box, an overlap beyond a physical limit (Guards::max_overlap_fraction of the smaller
// radius; at 1 a sphere's centre reaches the surface it presses on, beyond which a wall's nearest point and
// normal no longer belong to the contact that made the overlap), or energy that no source supplied beyond
// Guards::max_energy_error of the energy turnover: the ledger's residual (bookkeeping), or the total
// dissipation falling below its highest value (a step too large for the stiffness makes kinetic energy
// grow by itself; the per-contact dissipation W - Delta U then runs backwards).
//
// A pinch is a contact-step whose overlap lies above Guards::pinch_overlap_fraction of the smaller radius
// but below the limit: a granule squeezed between a flight and an edge, say. The contact law's
// small-strain basis (Hertz: delta << R) is exceeded there, but the ledger still closes over it, so the
// run goes on and the pinches are counted (Pinches): per contact class, how many, the largest and where,
// and the energy dissipated in those contact-steps; and along one axis of the box, where.
#pragma once

#include <vector>

#include "granutherm/dem/vec3.hpp"

namespace gt::dem {

/// Not state: a restart may change them (they change no trajectory before they stop one).
struct Guards {
  double max_overlap_fraction = 1.0;  ///< overlap / smaller radius that stops the run, 0 < x <= 1
  /// overlap / smaller radius above which a contact-step is a pinch, 0 < x <= 1 (at or above the limit none
  /// is: the run stops first)
  double pinch_overlap_fraction = 0.3;
  double max_energy_error = 0.02;  ///< energy from no source / energy turnover that stops the run
};

/// One contact class's pinches (class 0 granule-granule, 1 + w wall w) since the first step.
struct PinchClass {
  long long contact_steps = 0;
  double max_fraction = 0.0;  ///< the largest overlap / smaller radius
  double dissipated = 0.0;    ///< [J] in the contact-steps above the level
  // the largest: its step, time, granule (sphere id), partner (sphere id; -1 for a wall) and where
  long long step = -1;
  double time_s = 0.0;
  long long granule = -1, partner = -1;
  Vec3 position;  ///< the granule's centre [m]
};

/// A contact-step above the pinch level as a force pass found it (rare; gathered per thread, then
/// recorded in (class, slot) order so that the largest is the same at any thread count).
struct PinchEvent {
  int cls = 0;
  long long slot = 0;
  int a = -1, b = -1;  ///< particle indices (b = -1 for a wall)
  double fraction = 0.0;
};

/// Every pinch since the first step, by contact class and along one axis of the box.
struct Pinches {
  static constexpr int kBins = 40;
  std::vector<PinchClass> classes;
  std::vector<long long> axial;  ///< contact-steps of all classes per bin of [lo, hi] along `axis`
  int axis = 2;
  double lo = 0.0, hi = 1.0;  ///< [m]

  long long contact_steps() const;
  double max_fraction() const;
  double dissipated() const;  ///< [J]
  int largest_class() const;  ///< the class of the largest pinch, -1 if none
  int bin(double coordinate) const;
  double bin_lo(int k) const { return lo + (hi - lo) * k / kBins; }
  /// Adds one event (ids and position of its granule and partner filled in by the caller).
  void record(const PinchEvent& e, long long step, double time_s, long long granule, long long partner,
              const Vec3& x);
};

}  // namespace gt::dem
