// SPDX-License-Identifier: MIT
// What stops a run and what is only recorded (guards.hpp): the failures a force pass saw, its pinches, and
// the energy ledger's residual after each step.
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "granutherm/dem/system.hpp"
#include "system_internal.hpp"

namespace gt::dem {

using namespace detail;

// ---- Pinches
long long Pinches::contact_steps() const {
  long long n = 0;
  for (const PinchClass& c : classes) n += c.contact_steps;
  return n;
}

double Pinches::max_fraction() const {
  double m = 0.0;
  for (const PinchClass& c : classes) m = std::max(m, c.max_fraction);
  return m;
}

double Pinches::dissipated() const {
  double d = 0.0;
  for (const PinchClass& c : classes) d += c.dissipated;
  return d;
}

int Pinches::largest_class() const {
  int best = -1;
  for (int c = 0; c < static_cast<int>(classes.size()); ++c)
    if (classes[c].contact_steps > 0 && (best < 0 || classes[c].max_fraction > classes[best].max_fraction))
      best = c;
  return best;
}

int Pinches::bin(double coordinate) const {
  const double u = (coordinate - lo) / (hi - lo) * kBins;
  return std::clamp(static_cast<int>(std::floor(u)), 0, kBins - 1);
}

void Pinches::record(const PinchEvent& e, long long step, double time_s, long long granule, long long partner,
                     const Vec3& x) {
  PinchClass& c = classes.at(static_cast<size_t>(e.cls));
  ++c.contact_steps;
  ++axial.at(static_cast<size_t>(bin(x[axis])));
  if (e.fraction > c.max_fraction)  // strict: of equal ones the first in (step, class, slot) order stays
    c.max_fraction = e.fraction, c.step = step, c.time_s = time_s, c.granule = granule, c.partner = partner,
    c.position = x;
}

// ---- System
void System::set_guards(const Guards& g) {
  if (!(g.max_overlap_fraction > 0.0 && g.max_overlap_fraction <= 1.0))
    throw std::invalid_argument("Guards.max_overlap_fraction must be in (0, 1], got " +
                                std::to_string(g.max_overlap_fraction));
  if (!(g.pinch_overlap_fraction > 0.0 && g.pinch_overlap_fraction <= 1.0))
    throw std::invalid_argument("Guards.pinch_overlap_fraction must be in (0, 1], got " +
                                std::to_string(g.pinch_overlap_fraction));
  if (!(g.max_energy_error > 0.0 && g.max_energy_error <= 1.0))
    throw std::invalid_argument("Guards.max_energy_error must be in (0, 1], got " +
                                std::to_string(g.max_energy_error));
  cfg_.guards = g;
}

void System::reset_pinches() {
  const int axis = cfg_.pinch_axis;
  if (axis < 0 || axis > 2) throw std::invalid_argument("SystemConfig.pinch_axis must be 0, 1 or 2");
  pinches_ = Pinches{};
  pinches_.axis = axis;
  pinches_.lo = cfg_.box.lo[axis], pinches_.hi = cfg_.box.hi[axis];
  pinches_.axial.assign(Pinches::kBins, 0);
}

// The failures of a pass: the lowest index of the first kind in pass order, over all threads (as a serial
// pass would report).
void System::report_failures(const std::vector<ThreadSums>& threads) const {
  for (int k = 0; k < kFailureKinds; ++k) {
    Failure f;
    for (const ThreadSums& t : threads)
      if (t.failure[k].index < f.index) f = t.failure[k];
    if (f.kind == FailureKind::none) continue;
    const std::string dt = std::to_string(cfg_.dt);
    const std::string limit =
        " (beyond max_overlap_fraction = " + std::to_string(cfg_.guards.max_overlap_fraction) +
        " of the radius, the limit of a stable contact)";
    switch (f.kind) {
      case FailureKind::none:
        continue;
      case FailureKind::overlap_pair:
        fail("overlap " +
                 std::to_string(100.0 * f.value / std::min(p_.radius[f.particle], p_.radius[f.other])) +
                 " % of the radius" + limit,
             f.particle,
             "granule " + std::to_string(p_.id[f.particle]) + " - granule " + std::to_string(p_.id[f.other]),
             "time step too large for the contact stiffness or impact speed (dt = " + dt +
                 " s; reduce it), or granules inserted overlapping");
      case FailureKind::overlap_wall:
        fail(
            "overlap " + std::to_string(100.0 * f.value / p_.radius[f.particle]) + " % of the radius" + limit,
            f.particle, "granule " + std::to_string(p_.id[f.particle]) + " - wall " + walls_[f.other].name,
            "wall moving too fast or servo gain too high, or time step too large (dt = " + dt + " s)");
      case FailureKind::not_finite:
        fail("NaN or infinite velocity", f.particle, "",
             "time step too large (dt = " + dt +
                 " s; use <= 0.2 x Rayleigh time) or invalid material/contact parameters");
    }
  }
}

// The pass's pinches, in (class, slot) order so that the largest and its partner are the same at any
// thread count; `dissipated` holds the pass's pinch dissipation per class (block sums, in block order).
void System::record_pinches(const ForcePass& fp, const std::vector<ThreadSums>& threads,
                            const double* dissipated) {
  if (fp.setup) return;
  const size_t ncls = static_cast<size_t>(fp.L.ncls);
  if (pinches_.classes.size() != ncls) pinches_.classes.resize(ncls);
  std::vector<PinchEvent> events;
  for (const ThreadSums& t : threads) events.insert(events.end(), t.pinches.begin(), t.pinches.end());
  if (events.empty()) return;
  std::sort(events.begin(), events.end(), [](const PinchEvent& x, const PinchEvent& y) {
    return x.cls != y.cls ? x.cls < y.cls : x.slot < y.slot;
  });
  for (const PinchEvent& e : events)
    pinches_.record(e, step_, time_, p_.id[e.a], e.b >= 0 ? p_.id[e.b] : -1, p_.x[e.a]);
  for (size_t c = 0; c < ncls; ++c) pinches_.classes[c].dissipated += dissipated[c];
}

// Energy that no source supplied, beyond max_energy_error of the energy turnover (every term of the ledger
// in magnitude; the potential energy enters through E and E0, so that a bed far from z = 0 does not hide an
// error behind a large offset): (a) the ledger's residual, which holds velocity Verlet's own energy error
// (the trapezoid work over a step's displacement is not exactly its change of kinetic energy; the
// difference is O(dt^2) and grows fast with a step too large for the stiffness) and any bookkeeping error;
// (b) a fall of the total dissipation below its highest value so far: dissipation is W - Delta U per
// contact, so the error of the trapezoid against the elastic energy U(delta) of a stiff contact lands
// there and runs it backwards.
void System::check_energy() {
  const EnergyLedger& L = ledger_;
  const double dissipated = L.total_dissipated();
  double turnover = std::abs(L.total()) + std::abs(L.initial_total) + dissipated + std::abs(L.hook_work) +
                    std::abs(L.carried_in) + std::abs(L.carried_out);
  for (double w : L.wall_work) turnover += std::abs(w);
  const double tol = cfg_.guards.max_energy_error * turnover, r = L.residual();
  const double created = dissipated_peak_ - dissipated;
  dissipated_peak_ = std::max(dissipated_peak_, dissipated);
  const auto part = [&](double e) { return std::to_string(turnover > 0.0 ? std::abs(e) / turnover : 0.0); };
  const std::string limit = " of the energy turnover " + std::to_string(turnover) +
                            " J (beyond max_energy_error = " + std::to_string(cfg_.guards.max_energy_error) +
                            ")";
  const std::string dt = std::to_string(cfg_.dt);
  const std::string hint =
      "the granules' kinetic energy grows by itself: time step too large for the contact "
      "stiffness (dt = " +
      dt +
      " s; use <= 0.2 x Rayleigh time), NaN in the forces, or a granule or wall moved "
      "outside the System's bookkeeping";
  if (!(std::abs(r) <= tol))
    fail("energy from no source: the ledger's residual is " + std::to_string(r) + " J, " + part(r) + limit,
         -1, "", hint);
  if (!(created <= tol))
    fail("energy from no source: the dissipation fell by " + std::to_string(created) + " J, " +
             part(created) + limit,
         -1, "", hint);
}

}  // namespace gt::dem
