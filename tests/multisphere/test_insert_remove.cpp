// SPDX-License-Identifier: MIT
// Rigid multi-sphere pellets inserted and removed while the System runs (issue 5, pellets in the screw):
//  - a conveyor chute: pellets dropped onto a moving floor (plane walls: belt, back and side walls), a new
//    pellet every 6 ms, pellets removed when their centre of mass passes the outlet plane (most of them
//    touching the belt, some another pellet). The events are booked exactly: forking the run at an event
//    (checkpoint, restore), the step with the event and the same step without it move the residual alike,
//    to 1e-12 of the energy carried for an insertion and 1e-6 for a removal (whose partners' forces change:
//    the one step of the removed pellet's own contacts in the fork without it sets that floor, 6e-8; without
//    taking its contact forces out of its partners' last forces it would be 5e-6 to 1e-4). The whole run's
//    residual is the rigid-body ledger's O(dt) integration term (docs/multisphere.md, Energy ledger):
//    |residual| < 1e-3 of the dissipated energy and of wall work + carried energy, and it halves with dt;
//  - removing a body that touches another body, a third one lying on both, and the floor leaves the forces
//    of the others after one step as those of a System built without it (history-free contact law: Hertz
//    with e = 1, mu = mu_r = 0), and books exactly its energy and its contacts' elastic energy;
//  - bodies are renumbered in order when one is removed, Particles::body follows, the spheres stay on
//    their bodies;
//  - checkpoints taken with a removal pending and a pellet added since the last rebuild, and later, continue
//    bit-identically.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <memory>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "granutherm/dem/clump.hpp"
#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"

using namespace gt::dem;

namespace {

constexpr double kD = 3e-3;  // pellet diameter = length [m]

// ---- the conveyor chute ---------------------------------------------------------------------------------
// Box x in [0, 0.06] (back wall at 0, outlet plane at x_out, open end), y in [0, 0.012] (side walls),
// floor z = 0 moving at +x (a belt: a plane translated along itself), gravity -z. Soft pellets (G = 2e7 Pa)
// for a large step; hysteretic normal law, linear tangential spring, CDT rolling (the defaults).
struct Chute {
  static constexpr double x_out = 0.045, belt_speed = 0.2, width = 0.012, insert_dt = 0.006;
  long long insert_every = 0;  // steps between insertions
  std::unique_ptr<System> sys;
  ClumpTemplate t = cylinder_template(kD, kD);
};

// dt_fraction: of the Rayleigh time (the hysteretic spring's limit is 0.17 of it here, so 0.2 gives that).
Chute make_chute(double dt_fraction = 0.2) {
  MaterialTable m;
  const int g = m.add({"pellet", 1150.0, 2e7, 0.43, 5e6});
  const int w = m.add({"steel", 7850.0, 2e7, 0.43, 5e6});
  m.set_pair(g, g, {0.5, 0.5, 0.02});
  m.set_pair(g, w, {0.5, 0.4, 0.02});
  m.set_pair(w, w, {0.5, 0.4, 0.02});
  Chute c;
  const double rmin = *std::min_element(c.t.radius.begin(), c.t.radius.end());
  SystemConfig cfg;
  cfg.box.lo = {-0.005, -0.005, -0.005};
  cfg.box.hi = {0.06, Chute::width + 0.005, 0.04};
  cfg.gravity = {0, 0, -9.81};
  cfg.dt = compute_time_step(m, {g}, {w}, rmin, cfg.model, dt_fraction).chosen_s;
  cfg.skin = 0.1 * kD;
  c.insert_every = std::llround(Chute::insert_dt / cfg.dt);
  c.sys = std::make_unique<System>(cfg, m);
  System& s = *c.sys;
  const int belt = s.add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, w, "belt"));
  s.wall_mutable(belt).velocity = {Chute::belt_speed, 0, 0};
  s.add_wall(Wall::plane({0, 0, 0}, {1, 0, 0}, w, "back"));
  s.add_wall(Wall::plane({0, 0, 0}, {0, 1, 0}, w, "side_0"));
  s.add_wall(Wall::plane({0, Chute::width, 0}, {0, -1, 0}, w, "side_1"));
  return c;
}

// Tries to place pellet `id` (its spheres get ids id, id + 1) above the back of the belt, free of every
// sphere and wall by 0.05 mm; orientation, position and velocity from a sampler seeded with `seed` (a
// function of the step, so a restored run makes the same choices). Returns whether it was added.
bool insert_pellet(Chute& c, long long id, uint64_t seed) {
  System& s = *c.sys;
  NormalSampler rng(seed);
  const BodyShape sh = c.t.body(1150.0, 1.0 + 0.02 * (rng.uniform() - 0.5));
  const double gap = 5e-5;
  for (int tries = 0; tries < 40; ++tries) {
    const Vec3 x{0.004 + 0.012 * rng.uniform(), 0.003 + (Chute::width - 0.006) * rng.uniform(),
                 0.012 + 0.015 * rng.uniform()};
    const Quat q = random_orientations(1, seed * 41 + static_cast<uint64_t>(tries))[0];
    const Vec3 v{0.1 * (rng.uniform() - 0.5), 0.1 * (rng.uniform() - 0.5), -0.2 * rng.uniform()};
    const Vec3 w{20 * (rng.uniform() - 0.5), 20 * (rng.uniform() - 0.5), 20 * (rng.uniform() - 0.5)};
    bool clear = true;
    const Particles& p = s.particles();
    for (size_t k = 0; clear && k < sh.offset.size(); ++k) {
      const Vec3 xs = x + rotate(q, sh.offset[k]);
      const double r = sh.radius[k];
      clear = xs.x > r + gap && xs.y > r + gap && xs.y < Chute::width - r - gap && xs.z > r + gap;
      for (size_t j = 0; clear && j < p.size(); ++j) clear = norm(xs - p.x[j]) > r + p.radius[j] + gap;
    }
    if (!clear) continue;
    s.add_body(id, 0, sh, x, q, v, w);
    return true;
  }
  return false;
}

// Touching contacts of the spheres of body b in the last step: pairs with other bodies, walls.
struct Touching {
  int pairs = 0, walls = 0;
};
Touching touching_of(const System& s, int b) {
  Touching t;
  const long long id0 = s.bodies().first_sphere_id(b), id1 = id0 + s.bodies().sphere_count(b);
  auto mine = [&](long long id) { return id >= id0 && id < id1; };
  for (const ContactRecord& r : s.contacts()) {
    if (r.ended || !(r.overlap > 0.0)) continue;
    if (r.wall >= 0 && mine(r.id_a)) ++t.walls;
    if (r.wall < 0 && (mine(r.id_a) != mine(r.id_b))) ++t.pairs;
  }
  return t;
}

struct EventLog {
  int inserted = 0, removed = 0, removed_touching_pellet = 0, removed_touching_wall = 0;
};

// The run's events before step k (k > 0): pellets past the outlet leave, every insert_every steps one is
// added (ids and sampler seed from the step: a restored run makes the same choices).
void chute_events(Chute& c, long long k, EventLog* log = nullptr) {
  System& s = *c.sys;
  for (int b = 0; b < s.bodies().size(); ++b) {
    if (!(s.bodies().position(b).x > Chute::x_out)) continue;
    if (log) {
      const Touching t = touching_of(s, b);
      ++log->removed;
      log->removed_touching_pellet += t.pairs > 0;
      log->removed_touching_wall += t.walls > 0;
    }
    s.remove_body(b);
  }
  if (k % c.insert_every == 0 && insert_pellet(c, 1000 + 2 * (k / c.insert_every), 7 + k) && log)
    ++log->inserted;
}

// The four pellets dropped at the start.
void start_chute(Chute& c) {
  for (int k = 0; k < 4; ++k) ASSERT_TRUE(insert_pellet(c, 2 * k, 100 + static_cast<uint64_t>(k)));
}

// ---- comparison and checkpoints -------------------------------------------------------------------------
void put(std::vector<double>& o, const Vec3& v) {
  o.insert(o.end(), {v.x, v.y, v.z});
}

std::vector<double> observable(const System& s) {
  std::vector<double> o;
  const Particles& p = s.particles();
  for (size_t i = 0; i < p.size(); ++i) {
    o.push_back(static_cast<double>(p.id[i])), o.push_back(static_cast<double>(p.body[i]));
    put(o, p.x[i]), put(o, p.v[i]), put(o, p.omega[i]), put(o, p.force[i]), put(o, p.torque[i]);
  }
  const RigidBodies& b = s.bodies();
  for (int k = 0; k < b.size(); ++k) {
    o.push_back(static_cast<double>(b.first_sphere_id(k)));
    put(o, b.position(k)), put(o, b.velocity(k)), put(o, b.omega_body(k)), put(o, b.force(k)),
        put(o, b.torque(k));
    const Quat q = b.orientation(k);
    o.insert(o.end(), {q.w, q.x, q.y, q.z});
  }
  for (int w = 0; w < s.num_walls(); ++w) put(o, s.wall(w).point), put(o, s.wall_force(w));
  const EnergyLedger& L = s.ledger();
  o.insert(o.end(), {L.kinetic, L.rotational, L.potential, L.elastic, L.initial_total, L.carried_in,
                     L.carried_out, L.residual()});
  for (const auto& c : L.dissipated) o.insert(o.end(), c.begin(), c.end());
  o.insert(o.end(), L.wall_work.begin(), L.wall_work.end());
  for (const ContactRecord& c : s.contacts())
    o.insert(o.end(), {static_cast<double>(c.id_a), static_cast<double>(c.id_b), c.overlap, c.normal_force,
                       c.dissipated});
  o.insert(o.end(), {s.time(), static_cast<double>(s.step_count()), static_cast<double>(s.rebuild_count()),
                     static_cast<double>(s.pair_slots()), static_cast<double>(s.wall_slots())});
  return o;
}

size_t bit_differences(const std::vector<double>& a, const std::vector<double>& b) {
  if (a.size() != b.size()) return std::max(a.size(), b.size());
  size_t d = 0;
  for (size_t k = 0; k < a.size(); ++k) d += std::memcmp(&a[k], &b[k], sizeof(double)) != 0;
  return d;
}

std::string checkpoint_of(const System& s) {
  std::ostringstream o(std::ios::binary);
  s.save_checkpoint(o);
  return o.str();
}

// ---- the chute run --------------------------------------------------------------------------------------
struct ChuteRun {
  EventLog log;
  int max_bodies = 0;
  double dt = 0, wall_work = 0, carried_in = 0, carried_out = 0, dissipated = 0, residual = 0;
  double worst_rel = 0;  // worst |residual| / (|wall work| + carried) after the first 10 % of the run
  // forks: events checked against the same step without them
  int forks = 0, forked_insertions = 0, forked_removals = 0, forked_touching_pellet = 0;
  // worst |residual(with) - residual(without)| / energy carried, steps with and without a removal
  double worst_fork_removal = 0, worst_fork_insertion = 0;
  double scale() const { return std::abs(wall_work) + carried_in + carried_out; }
};

// 0.45 s of the chute. fork: at event steps after the first fifth of the run (every one with a removal, the
// first 4 with an insertion), the state before the events is checkpointed into a second System that takes
// the same step without them.
ChuteRun run_chute(double dt_fraction, bool fork) {
  Chute c = make_chute(dt_fraction);
  System& s = *c.sys;
  start_chute(c);
  ChuteRun out;
  out.dt = s.dt();
  const long long n = static_cast<long long>(0.45 / s.dt());
  for (long long k = 0; k < n; ++k) {
    bool due = k > 0 && k % c.insert_every == 0, leaving = false;
    for (int b = 0; b < s.bodies().size(); ++b) leaving = leaving || s.bodies().position(b).x > Chute::x_out;
    if (fork && k > n / 5 && (leaving || (due && out.forked_insertions < 4))) {
      Chute without = make_chute(dt_fraction);
      std::ostringstream o(std::ios::binary);
      s.save_checkpoint(o);
      std::istringstream in(o.str(), std::ios::binary);
      without.sys->restore_checkpoint(in);
      const EventLog before = out.log;
      const double in0 = s.ledger().carried_in, out0 = s.ledger().carried_out;
      chute_events(c, k, &out.log);
      const double carried = (s.ledger().carried_in - in0) + (s.ledger().carried_out - out0);
      s.step();
      without.sys->step();
      if (carried > 0.0) {
        ++out.forks;
        out.forked_insertions += out.log.inserted - before.inserted;
        out.forked_removals += out.log.removed - before.removed;
        out.forked_touching_pellet += out.log.removed_touching_pellet - before.removed_touching_pellet;
        const double e = std::abs(s.ledger().residual() - without.sys->ledger().residual()) / carried;
        double& worst = out.log.removed != before.removed ? out.worst_fork_removal : out.worst_fork_insertion;
        worst = std::max(worst, e);
      }
    } else {
      if (k > 0) chute_events(c, k, &out.log);
      s.step();
    }
    out.max_bodies = std::max(out.max_bodies, s.bodies().size());
    const EnergyLedger& L = s.ledger();
    const double scale = std::abs(L.total_wall_work()) + L.carried_in + L.carried_out;
    if (k > n / 10) out.worst_rel = std::max(out.worst_rel, std::abs(L.residual()) / scale);
  }
  const EnergyLedger& L = s.ledger();
  out.wall_work = L.total_wall_work(), out.carried_in = L.carried_in, out.carried_out = L.carried_out;
  out.dissipated = L.total_dissipated(), out.residual = L.residual();
  return out;
}

void print(const char* what, const ChuteRun& r) {
  std::printf(
      "%s: dt %.3g s, %d pellets inserted (+4 at the start), %d removed (%d touching a pellet, %d a wall), "
      "at most %d at once; belt work %.4e J, carried in %.4e J, out %.4e J, dissipated %.4e J; residual "
      "%.3e J = %.2e of wall work + carried (worst after the first 10 %% %.2e), %.2e of the dissipation\n",
      what, r.dt, r.log.inserted, r.log.removed, r.log.removed_touching_pellet, r.log.removed_touching_wall,
      r.max_bodies, r.wall_work, r.carried_in, r.carried_out, r.dissipated, r.residual,
      std::abs(r.residual) / r.scale(), r.worst_rel, std::abs(r.residual) / r.dissipated);
}

}  // namespace

// The ledger closes with pellets inserted and removed during the run: each event exactly (forks), the
// whole run to the rigid-body ledger's O(dt) term (0.2 and 0.1 of the Rayleigh time).
TEST(BodyFeed, LedgerClosesWithPelletsInsertedAndRemoved) {
  const ChuteRun a = run_chute(0.2, true), h = run_chute(0.1, false);
  print("chute", a);
  print("chute at dt/2", h);
  std::printf(
      "chute forks: %d event steps (%d insertions, %d removals, %d of them touching a pellet): worst "
      "|residual with - without| / energy carried %.2e (removals), %.2e (insertions only)\n",
      a.forks, a.forked_insertions, a.forked_removals, a.forked_touching_pellet, a.worst_fork_removal,
      a.worst_fork_insertion);
  EXPECT_GE(a.log.inserted, 60);
  EXPECT_GE(a.log.removed, 20);
  EXPECT_GE(a.log.removed_touching_wall, 10);
  EXPECT_GE(a.log.removed_touching_pellet, 5);
  EXPECT_GT(a.wall_work, 0.0);
  EXPECT_GE(a.forked_insertions, 4);
  EXPECT_GE(a.forked_removals, 15);
  EXPECT_GE(a.forked_touching_pellet, 5);
  // without taking the leaving pellet's contact forces out of its partners' last forces, the removals that
  // touch a pellet give 5e-6 to 1e-4 here (the partner's unbooked half kick)
  EXPECT_LT(a.worst_fork_removal, 1e-6);
  EXPECT_LT(a.worst_fork_insertion, 1e-12);
  EXPECT_LT(std::abs(a.residual) / a.dissipated, 1e-3);
  EXPECT_LT(std::abs(a.residual) / a.scale(), 1e-3);
  EXPECT_LT(a.worst_rel, 5e-3);
  EXPECT_LT(std::abs(h.residual) / h.dissipated, 0.7 * std::abs(a.residual) / a.dissipated);
}

namespace {

// Three horizontal cylinders (axis along y, 2 spheres each): A and B side by side on the floor, touching;
// C lying on both. Hertz with e = 1, mu = mu_r = 0: forces without history, so a System rebuilt from the
// state agrees with the running one.
struct Trio {
  std::unique_ptr<System> sys;
  BodyShape shape;
};

std::unique_ptr<System> elastic_system() {
  MaterialTable m;
  const int g = m.add({"pellet", 1150.0, 2e7, 0.43, 5e6});
  const int w = m.add({"steel", 1150.0, 2e7, 0.43, 5e6});
  m.set_pair(g, g, {1.0, 0.0, 0.0});
  m.set_pair(g, w, {1.0, 0.0, 0.0});
  m.set_pair(w, w, {1.0, 0.0, 0.0});
  SystemConfig c;
  c.box.lo = {-0.02, -0.02, -0.005};
  c.box.hi = {0.02, 0.02, 0.02};
  c.gravity = {0, 0, -9.81};
  c.model.normal = NormalLaw::hertz_mindlin;
  c.model.tangential = TangentialStiffness::mindlin;
  c.dt = compute_time_step(m, {g}, {w}, 1.5e-3, c.model, 0.2).chosen_s;
  c.skin = 0.1 * kD;
  auto s = std::make_unique<System>(c, m);
  s->add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, w, "floor"));
  return s;
}

Trio make_trio() {
  Trio t{elastic_system(), cylinder_template(kD, kD).body(1150.0)};
  const double r = t.shape.radius[0], dp = 1e-3 * r, dw = 1.5e-3 * r;  // pair and floor overlaps
  const Quat lying = axis_angle({1, 0, 0}, 0.5 * std::numbers::pi);
  const double ha = r - 0.5 * dp, z0 = r - dw;
  const double h = std::sqrt((2 * r - dp) * (2 * r - dp) - ha * ha);
  t.sys->add_body(0, 0, t.shape, {-ha, 0, z0}, lying, {0.01, 0, 0}, {0, 0.5, 0});      // A
  t.sys->add_body(10, 0, t.shape, {ha, 0, z0}, lying, {0, 0.005, 0}, {0.2, 0, 0});     // B
  t.sys->add_body(20, 0, t.shape, {0, 0, z0 + h}, lying, {0, 0, -0.01}, {0, 0, 0.3});  // C
  return t;
}

// Hertz stored energy 8/15 E* sqrt(R*) d^(5/2) for equal materials (E* = E / (2 (1 - nu^2))).
double hertz_energy(double rstar, double overlap) {
  const double E = 2 * 2e7 * 1.43, estar = E / (2 * (1 - 0.43 * 0.43));
  return 8.0 / 15.0 * estar * std::sqrt(rstar) * std::pow(overlap, 2.5);
}

}  // namespace

// Removing A (touching B, C and the floor) between steps: after one step the forces and torques on B and C
// are those of a System that never had A, started from the same state (up to round-off: 1e-9 of the
// largest force); carried_out is A's kinetic, rotational and potential energy plus the Hertz energy of
// its six touching contacts (one sphere pair on each side of the axis with B and with C, two with the
// floor).
TEST(BodyFeed, RemovedBodyLeavesTheForcesOfASystemWithoutIt) {
  Trio t = make_trio();
  System& s = *t.sys;
  s.run(5);
  // A touches B, C and the floor with both its spheres
  const Touching ta = touching_of(s, 0);
  ASSERT_EQ(ta.pairs, 4);
  ASSERT_EQ(ta.walls, 2);
  const RigidBodies& b = s.bodies();
  // expected carried energy of A
  double expected = 0.5 * b.mass(0) * dot(b.velocity(0), b.velocity(0)) -
                    b.mass(0) * dot(s.config().gravity, b.position(0));
  {
    const Vec3 I = b.inertia(0), w = b.omega_body(0);
    expected += 0.5 * (I.x * w.x * w.x + I.y * w.y * w.y + I.z * w.z * w.z);
    const double r = t.shape.radius[0];
    for (const ContactRecord& c : s.contacts()) {
      if (c.ended || !(c.overlap > 0.0) || c.id_a > 1) continue;  // A's spheres are ids 0, 1 (lower ids)
      expected += hertz_energy(c.wall >= 0 ? r : 0.5 * r, c.overlap);
    }
  }
  // the reference: B and C alone, in the state they have now
  auto ref = elastic_system();
  for (int k : {1, 2})
    ref->add_body(b.first_sphere_id(k), 0, t.shape, b.position(k), b.orientation(k), b.velocity(k),
                  b.omega_world(k));
  const Vec3 f_c_from_a = b.force(2);  // C's force before (includes A's push)
  const double out0 = s.ledger().carried_out;
  s.remove_body(0);
  s.remove_body(0);                 // a second call does nothing
  ASSERT_EQ(s.bodies().size(), 3);  // applied at the next step
  s.step();
  ref->step();
  ASSERT_EQ(s.bodies().size(), 2);
  EXPECT_EQ(s.bodies().first_sphere_id(0), 10);
  EXPECT_EQ(s.bodies().first_sphere_id(1), 20);
  EXPECT_EQ(s.particles().size(), 4u);
  double fmax = 0.0, tmax = 0.0, worst_f = 0.0, worst_t = 0.0, worst_x = 0.0;
  for (int k = 0; k < 2; ++k) {
    fmax = std::max(fmax, norm(ref->bodies().force(k)));
    tmax = std::max(tmax, norm(ref->bodies().torque(k)));
  }
  for (int k = 0; k < 2; ++k) {
    worst_f = std::max(worst_f, norm(s.bodies().force(k) - ref->bodies().force(k)) / fmax);
    worst_t = std::max(worst_t, norm(s.bodies().torque(k) - ref->bodies().torque(k)) / tmax);
    worst_x = std::max(worst_x, norm(s.bodies().position(k) - ref->bodies().position(k)));
  }
  const double carried = s.ledger().carried_out - out0;
  std::printf(
      "removed body: forces on the others vs a System without it: %.2e of the largest force, torques %.2e, "
      "positions %.2e m; C's force changed by %.2e of it; carried out %.6e J, expected %.6e J (rel. %.1e)\n",
      worst_f, worst_t, worst_x, norm(s.bodies().force(1) - f_c_from_a) / norm(f_c_from_a), carried, expected,
      std::abs(carried / expected - 1));
  EXPECT_LT(worst_f, 1e-9);
  EXPECT_LT(worst_t, 1e-9);
  EXPECT_LT(worst_x, 1e-15);
  EXPECT_GT(norm(s.bodies().force(1) - f_c_from_a), 0.1 * norm(f_c_from_a));  // A's removal mattered
  EXPECT_NEAR(carried / expected, 1.0, 1e-9);
  // the contact pairs of the remaining bodies are those of the reference
  auto pairs = s.neighbor_pairs(), rpairs = ref->neighbor_pairs();
  std::sort(pairs.begin(), pairs.end()), std::sort(rpairs.begin(), rpairs.end());
  EXPECT_EQ(pairs, rpairs);
  EXPECT_EQ(s.touching_pairs(), ref->touching_pairs());
}

// Bodies after a removed one move down in order; Particles::body follows; every sphere stays where its
// body puts it; adding after removing works; body spheres cannot be removed one by one.
TEST(BodyFeed, RemovalRenumbersBodiesAndSpheres) {
  Chute c = make_chute();
  System& s = *c.sys;
  for (int k = 0; k < 6; ++k) ASSERT_TRUE(insert_pellet(c, 2 * k, 300 + static_cast<uint64_t>(k)));
  s.run(50);
  EXPECT_THROW(s.remove_particle(2), std::invalid_argument);
  EXPECT_THROW(s.remove_body(6), std::invalid_argument);
  s.remove_body(1), s.remove_body(4);
  ASSERT_TRUE(insert_pellet(c, 100, 77));  // index 6 now, 4 after the step
  s.step();
  const RigidBodies& b = s.bodies();
  ASSERT_EQ(b.size(), 5);
  const long long expect_first[] = {0, 4, 6, 10, 100};
  for (int k = 0; k < 5; ++k) EXPECT_EQ(b.first_sphere_id(k), expect_first[k]);
  const Particles& p = s.particles();
  ASSERT_EQ(p.size(), 10u);
  for (size_t i = 0; i < p.size(); ++i) {
    const int k = p.body[i];
    ASSERT_GE(k, 0);
    const long long j = p.id[i] - b.first_sphere_id(k);
    ASSERT_TRUE(j >= 0 && j < b.sphere_count(k)) << "sphere " << p.id[i] << " on body " << k;
    EXPECT_LT(
        norm(p.x[i] - b.position(k) - rotate(b.orientation(k), b.sphere_offset(k, static_cast<int>(j)))),
        1e-15);
  }
  s.run(20);
  EXPECT_EQ(s.bodies().size(), 5);
}

// Checkpoints of the chute: (1) at a step with a pellet added and removals pending (so the next step
// rebuilds and compacts), (2) later, right after a rebuild; each restored into a fresh System of the case
// and continued to the end: the same bits as the run that never stopped, and the same final checkpoint.
TEST(BodyFeed, CheckpointWithInsertionsAndRemovalsContinuesBitIdentically) {
  Chute a = make_chute();
  start_chute(a);
  const long long n = 45000;
  struct Ck {
    long long step = -1;
    std::string bytes;
    int bodies = 0;
  };
  Ck ck[2];
  long long rebuilds = a.sys->rebuild_count();
  for (long long k = 0; k < n; ++k) {
    const double out0 = a.sys->ledger().carried_out;
    const int bodies0 = a.sys->bodies().size();
    if (k > 0) chute_events(a, k);
    const bool removal = a.sys->ledger().carried_out != out0;
    const bool added = a.sys->bodies().size() > bodies0;  // removals are applied by the step
    const bool rebuilt = a.sys->rebuild_count() != rebuilds;
    rebuilds = a.sys->rebuild_count();
    if (ck[0].step < 0 && k > 20000 && removal) {
      // and a pellet added in the same pause (only here: this step's events are in the checkpoint)
      if (!added) {
        ASSERT_TRUE(insert_pellet(a, 5000, 999));
      }
      ck[0] = {k, checkpoint_of(*a.sys), a.sys->bodies().size()};
    } else if (ck[0].step >= 0 && ck[1].step < 0 && k > ck[0].step + 3000 && rebuilt) {
      ck[1] = {k, checkpoint_of(*a.sys), a.sys->bodies().size()};
    }
    a.sys->step();
  }
  std::printf(
      "chute checkpoints at steps %lld (%d bodies, a removal pending, one added) and %lld (%d bodies)\n",
      ck[0].step, ck[0].bodies, ck[1].step, ck[1].bodies);
  ASSERT_GT(ck[0].step, 0) << "no removal after step 20000: change the run";
  ASSERT_GT(ck[1].step, 0);
  for (const Ck& c : ck) {
    SCOPED_TRACE("restart at step " + std::to_string(c.step));
    Chute b = make_chute();
    std::istringstream in(c.bytes, std::ios::binary);
    b.sys->restore_checkpoint(in);
    EXPECT_EQ(checkpoint_of(*b.sys), c.bytes);
    for (long long k = c.step; k < n; ++k) {
      if (k != c.step) chute_events(b, k);  // the events of the checkpoint's step are in it
      b.sys->step();
    }
    EXPECT_EQ(bit_differences(observable(*a.sys), observable(*b.sys)), 0u) << "restored run differs";
    EXPECT_EQ(checkpoint_of(*a.sys), checkpoint_of(*b.sys)) << "end states differ";
  }
}
