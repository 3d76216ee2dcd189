// SPDX-License-Identifier: MIT
// System-level checks: neighbor list vs brute force, determinism across runs and thread counts, energy
// ledger closure, contact view (records and in-place slots), rotating wall torque, failure diagnosis, size
// sampling, removal.
#include <gtest/gtest.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <map>
#include <numbers>
#include <set>
#include <utility>

#include "dem_test_util.hpp"
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmissing-field-initializers"
#include "granutherm/common/error.hpp"
#pragma GCC diagnostic pop
#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"

using namespace gt::dem;
using gt::dem::testing::open_config;
using gt::dem::testing::two_materials;

namespace {

std::set<std::pair<long long, long long>> brute_force_pairs(const System& s) {
  const auto& p = s.particles();
  const Box& b = s.config().box;
  std::set<std::pair<long long, long long>> out;
  for (size_t i = 0; i < p.size(); ++i)
    for (size_t j = i + 1; j < p.size(); ++j) {
      Vec3 d = p.x[i] - p.x[j];
      for (int k = 0; k < 3; ++k)
        if (b.periodic[k]) {
          const double L = b.hi[k] - b.lo[k];
          d[k] -= L * std::round(d[k] / L);
        }
      const double rc = p.radius[i] + p.radius[j] + s.skin();
      if (dot(d, d) < rc * rc) out.insert({std::min(p.id[i], p.id[j]), std::max(p.id[i], p.id[j])});
    }
  return out;
}

void random_spheres(System& s, int n, Vec3 lo, Vec3 hi, uint64_t seed) {
  NormalSampler rng(seed);
  const auto d = truncated_normal_diameters(static_cast<size_t>(n), 3e-3, 1e-4, seed);
  for (int i = 0; i < n; ++i) {
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[k] = lo[k] + (hi[k] - lo[k]) * rng.uniform();
    s.add_particle(10 * i + 7, 0, 0.5 * d[i], x);
  }
}

// B1 start state (dense, sheared, servo plate): the hardest realistic case for determinism.
System b1_system(const NormalLaw law = NormalLaw::hertz_mindlin) {
  const Dump dump = read_liggghts_dump(std::string(GT_SOURCE_DIR) + "/bench/b1/start_state.dump");
  SystemConfig c;
  c.box.lo = {0, 0, -0.01};
  c.box.hi = {0.084, 0.084, 0.08};
  c.box.periodic = {true, true, false};
  c.dt = 1.309304e-6;
  c.skin = 3e-4;
  c.model.normal = law;
  MaterialTable m;
  m.add({"g", 1150, 6e8, 0.43, 5e7});
  m.add({"w", 7850, 6e8, 0.43, 5e7});
  m.set_pair(0, 0, {0.65, 0.5, 0.01});
  m.set_pair(0, 1, {0.65, 0.25, 0.01});
  System s(c, m);
  s.add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, 1, "bottom"));
  s.wall_mutable(0).velocity = {-1, 0, 0};
  s.add_wall(Wall::plane({0, 0, 0.0251486}, {0, 0, -1}, 1, "plate").with_servo(7056, 2.0));
  for (const auto& a : dump.atoms) s.add_particle(a.id, 0, a.radius, a.x, a.v, a.omega);
  return s;
}

struct State {
  std::vector<long long> id;
  std::vector<Vec3> x, v, w;
};
State snapshot(const System& s) {
  const auto& p = s.particles();
  return {p.id, p.x, p.v, p.omega};
}
bool bitwise_equal(const State& a, const State& b) {
  if (a.id != b.id) return false;
  for (size_t i = 0; i < a.x.size(); ++i)
    for (int k = 0; k < 3; ++k)
      if (a.x[i][k] != b.x[i][k] || a.v[i][k] != b.v[i][k] || a.w[i][k] != b.w[i][k]) return false;
  return true;
}

}  // namespace

TEST(NeighborList, EqualsBruteForceOpenAndPeriodic) {
  for (int periodic_axes : {0, 2, 3}) {
    SystemConfig c = open_config(1e-6, {0, 0, 0}, {0.03, 0.025, 0.02});
    for (int k = 0; k < periodic_axes; ++k) c.box.periodic[k] = true;
    System s(c, two_materials(0.65, 0.5, 0.01));
    random_spheres(s, 600, {0, 0, 0}, {0.03, 0.025, 0.02}, 42 + periodic_axes);
    s.force_rebuild();
    const auto list = s.neighbor_pairs();
    const std::set<std::pair<long long, long long>> got(list.begin(), list.end());
    EXPECT_EQ(got.size(), list.size()) << "duplicate pairs";
    const auto expected = brute_force_pairs(s);
    EXPECT_GT(expected.size(), 500u);
    EXPECT_EQ(got, expected) << "periodic axes " << periodic_axes;
  }
}

TEST(NeighborList, SmallPeriodicBoxWithTwoCells) {
  SystemConfig c = open_config(1e-6, {0, 0, 0}, {0.015, 0.015, 0.015});
  c.box.periodic = {true, true, true};
  System s(c, two_materials(0.65, 0.5, 0.01));
  random_spheres(s, 80, {0, 0, 0}, {0.015, 0.015, 0.015}, 3);
  s.force_rebuild();
  const auto list = s.neighbor_pairs();
  const std::set<std::pair<long long, long long>> got(list.begin(), list.end());
  EXPECT_EQ(got, brute_force_pairs(s));
}

// Every term of the energy ledger, in a fixed order.
std::vector<double> ledger_terms(const System& s) {
  const EnergyLedger& L = s.ledger();
  std::vector<double> v = {L.kinetic, L.rotational, L.potential, L.elastic, L.initial_total, L.hook_work};
  for (const auto& d : L.dissipated) v.insert(v.end(), d.begin(), d.end());
  v.insert(v.end(), L.wall_work.begin(), L.wall_work.end());
  return v;
}

// The pinches (guards.hpp), every term in a fixed order: per class the count, the largest, its step,
// granule and partner and the energy; then the axial bins.
std::vector<double> pinch_terms(const System& s) {
  std::vector<double> v;
  for (const PinchClass& c : s.pinches().classes)
    v.insert(v.end(), {static_cast<double>(c.contact_steps), c.max_fraction, static_cast<double>(c.step),
                       static_cast<double>(c.granule), static_cast<double>(c.partner), c.dissipated});
  for (long long n : s.pinches().axial) v.push_back(static_cast<double>(n));
  return v;
}

// The trajectory, every ledger term and every pinch term (the level set low, so that thousands of
// contact-steps count) have the same bits for 1, 2 and 3 threads (the sums are taken per work block of
// fixed size, whichever thread does it; the pinches are recorded in slot order), and for two runs with the
// same count.
TEST(Determinism, RepeatedRunsAndThreadCountsAgreeBitwise) {
  const int saved = omp_get_max_threads();
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    System s = b1_system();
    s.set_guards({.max_overlap_fraction = 1.0, .pinch_overlap_fraction = 0.004});
    s.run(100);
    std::vector<double> terms = ledger_terms(s), pinch = pinch_terms(s);
    EXPECT_GT(s.pinches().contact_steps(), 1000);
    EXPECT_GT(s.pinches().dissipated(), 0.0);
    terms.insert(terms.end(), pinch.begin(), pinch.end());
    return std::make_pair(snapshot(s), terms);
  };
  const auto a = run(1), b = run(1), c = run(2), d = run(3);
  omp_set_num_threads(saved);
  EXPECT_TRUE(bitwise_equal(a.first, b.first)) << "two runs with one thread differ";
  EXPECT_TRUE(bitwise_equal(a.first, c.first)) << "1 and 2 threads differ";
  EXPECT_TRUE(bitwise_equal(a.first, d.first)) << "1 and 3 threads differ";
  ASSERT_EQ(a.second.size(), c.second.size());
  ASSERT_GT(a.second.size(), 10u);
  for (size_t k = 0; k < a.second.size(); ++k) {
    EXPECT_EQ(std::memcmp(&a.second[k], &b.second[k], sizeof(double)), 0) << "ledger or pinch term " << k;
    EXPECT_EQ(std::memcmp(&a.second[k], &c.second[k], sizeof(double)), 0)
        << "ledger term " << k << ", 2 threads";
    EXPECT_EQ(std::memcmp(&a.second[k], &d.second[k], sizeof(double)), 0)
        << "ledger term " << k << ", 3 threads";
  }
  EXPECT_GT(std::abs(a.second[0]), 0.0);
}

TEST(Ledger, ClosesForSettlingBedAndShrinksWithDt) {
  auto run = [](double dt_fraction, double* rel) {
    MaterialTable m = two_materials(0.65, 0.5, 0.01);
    ContactModel model;
    const double dt = compute_time_step(m, {0}, {1}, 1.425e-3, model).chosen_s * dt_fraction;
    SystemConfig c = open_config(dt, {0, 0, -0.001}, {0.033, 0.033, 0.05});
    c.box.periodic = {true, true, false};
    c.gravity = {0, 0, -9.81};
    System s(c, m);
    s.add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, 1, "floor"));
    const auto d = truncated_normal_diameters(1000, 3e-3, 7.5e-5, 11);
    const SpherePlacement pl = loose_packing(d, {0, 0, 0}, {0.033, 0.033, 0.05}, 5, 0.01);
    for (size_t i = 0; i < d.size(); ++i) s.add_particle(static_cast<long long>(i), 0, pl.radius[i], pl.x[i]);
    double max_res = 0.0;
    const double steps = 0.02 / dt;
    for (long long k = 0; k < steps; ++k) {
      s.step();
      max_res = std::max(max_res, std::abs(s.ledger().residual()));
    }
    const double scale = s.ledger().total_dissipated();
    *rel = max_res / scale;
    return s.ledger();
  };
  double r1 = 0, r2 = 0;
  const EnergyLedger l1 = run(1.0, &r1);
  run(0.5, &r2);
  EXPECT_GT(l1.total_dissipated(), 0.0);
  EXPECT_GT(l1.dissipated[0][kTangentialSlip] + l1.dissipated[1][kTangentialSlip], 0.0);
  EXPECT_GT(l1.dissipated[0][kDamping], 0.0);
  EXPECT_GT(l1.dissipated[0][kRolling], 0.0);
  EXPECT_LT(r1, 1e-3);
  EXPECT_LT(r2, 0.5 * r1) << "residuals " << r1 << " " << r2;
  std::printf("settling bed: dissipated %.4e J, max |residual|/dissipated %.2e (dt), %.2e (dt/2)\n",
              l1.total_dissipated(), r1, r2);
}

TEST(Ledger, RotatingDrumDriveWorkMatchesTorqueAndCloses) {
  MaterialTable m = two_materials(0.65, 0.5, 0.05);
  SystemConfig c = open_config(1e-6, {-0.012, 0, -0.012}, {0.012, 0.012, 0.012});
  c.box.periodic = {false, true, false};
  c.gravity = {0, 0, -9.81};
  System s(c, m);
  const double omega = 30.0;
  Wall drum = Wall::cylinder({0, 0, 0}, {0, 1, 0}, 0.01, true, 1, "drum");
  drum.omega = {0, omega, 0};
  s.add_wall(drum);
  const auto d = truncated_normal_diameters(80, 2.5e-3, 5e-5, 2);
  const SpherePlacement pl = loose_packing(d, {-0.007, 0, -0.007}, {0.007, 0.012, 0.007}, 9, 0.02);
  for (size_t i = 0; i < d.size(); ++i) s.add_particle(static_cast<long long>(i), 0, pl.radius[i], pl.x[i]);
  double torque_work = 0.0;
  for (int k = 0; k < 30000; ++k) {
    s.step();
    torque_work += s.wall_torque(0, {0, 1, 0}, {0, 0, 0}) * (-omega) * s.dt();
  }
  const EnergyLedger& L = s.ledger();
  ASSERT_GT(L.wall_work[0], 0.0);
  EXPECT_LT(std::abs(L.residual()) / L.total_dissipated(), 1e-3);
  // granules' torque on the drum times -omega is the drive power (the drum is pushed back)
  EXPECT_NEAR(torque_work, L.wall_work[0], 0.02 * L.wall_work[0]);
  EXPECT_GT(L.dissipated[1][kRolling], 0.0);
}

TEST(ContactView, DissipationPerContactSumsToLedger) {
  System s = b1_system();
  s.run(5);
  s.reset_contact_dissipation();
  const double before = s.ledger().total_dissipated();
  s.run(300);  // includes a neighbor rebuild and separating contacts
  const double after = s.ledger().total_dissipated();
  const auto cs = s.contacts();
  double sum = 0.0;
  long long touching_pairs = 0, wall_contacts = 0;
  for (const auto& c : cs) {
    sum += c.dissipated;
    if (!c.ended && c.wall < 0) ++touching_pairs;
    if (!c.ended && c.wall >= 0) {
      ++wall_contacts;
      EXPECT_GT(c.overlap, 0.0);
    }
  }
  EXPECT_GT(s.rebuild_count(), 1);
  EXPECT_EQ(touching_pairs, s.touching_pairs());
  EXPECT_GT(wall_contacts, 100);
  EXPECT_NEAR(sum, after - before, 1e-9 * (after - before));
  // plate force = sum of its contacts' normal forces (no friction along z on a flat plate)
  double fplate = 0.0;
  for (const auto& c : cs)
    if (c.wall == 1 && !c.ended) fplate += c.normal_force;
  EXPECT_NEAR(fplate, -dot(s.wall_force(1), s.wall(1).normal), 1e-6 * fplate);
}

// contact_slots(): the in-place view agrees with the copied records (pairs, periodic images, walls) and
// its CSR lists every pair slot once from each side.
TEST(ContactView, SlotsAgreeWithRecords) {
  System s = b1_system();
  s.run(300);  // past a rebuild
  const ContactSlots v = s.contact_slots();
  const auto& p = s.particles();
  std::map<std::pair<int, int>, double> pair_overlap, wall_overlap;
  for (const auto& c : s.contacts()) {
    if (c.ended) continue;
    if (c.wall < 0)
      pair_overlap[{c.a, c.b}] = c.overlap;
    else
      wall_overlap[{c.a, c.wall}] = c.overlap;
  }
  long long touching = 0, periodic = 0;
  for (size_t k = 0; k < v.pairs; ++k) {
    const Vec3 d = v.pair_separation(k);
    const double overlap = p.radius[v.pair_a[k]] + p.radius[v.pair_b[k]] - norm(d);
    EXPECT_EQ(v.pair_touching[k] != 0, overlap > 0.0) << k;
    if (!v.pair_touching[k]) continue;
    ++touching;
    periodic += v.pair_shift[k] != 13;
    const auto it = pair_overlap.find({v.pair_a[k], v.pair_b[k]});
    ASSERT_NE(it, pair_overlap.end());
    EXPECT_EQ(it->second, overlap);
  }
  EXPECT_EQ(touching, s.touching_pairs());
  EXPECT_GT(periodic, 50);
  std::vector<int> seen(v.pairs, 0);
  for (size_t i = 0; i < p.size(); ++i)
    for (int e = v.pair_start[i]; e < v.pair_start[i + 1]; ++e) {
      const int slot = v.pair_entry[e] >> 1, side = v.pair_entry[e] & 1;
      EXPECT_EQ(side ? v.pair_b[slot] : v.pair_a[slot], static_cast<int>(i));
      seen[slot] += 1 + side;  // 1 (a) + 2 (b)
    }
  for (size_t k = 0; k < v.pairs; ++k) EXPECT_EQ(seen[k], 3) << k;
  long long wall_touching = 0;
  for (size_t i = 0; i < p.size(); ++i)
    for (int e = v.wall_start[i]; e < v.wall_start[i + 1]; ++e) {
      EXPECT_EQ(v.wall_particle[e], static_cast<int>(i));
      if (!v.wall_touching[e]) {
        EXPECT_EQ(v.wall_overlap[e], 0.0);
        continue;
      }
      ++wall_touching;
      const auto it = wall_overlap.find({static_cast<int>(i), v.wall_index[e]});
      ASSERT_NE(it, wall_overlap.end());
      EXPECT_NEAR(v.wall_overlap[e], it->second, 1e-15);
      EXPECT_GT(v.wall_overlap[e], 0.0);
    }
  EXPECT_EQ(wall_touching, static_cast<long long>(wall_overlap.size()));
  EXPECT_EQ(v.walls, s.wall_slots());
}

TEST(Failure, OverlapAndEscapeAreDiagnosed) {
  // beyond the default limit (the centre on the other's surface), and beyond a limit set lower
  for (const auto& [distance, limit] : {std::pair{0.2e-3, 1.0}, std::pair{1e-3, 0.3}}) {
    SystemConfig c = open_config(1e-6);
    c.guards.max_overlap_fraction = limit;
    System s(c, two_materials(0.65, 0.5, 0.01));
    s.add_particle(5, 0, 1e-3, {0, 0, 0});
    s.add_particle(9, 0, 1e-3, {distance, 0, 0});  // 180 %, 100 % overlap
    try {
      s.step();
      FAIL() << "no error";
    } catch (const gt::SimulationError& e) {
      EXPECT_NE(e.diagnosis().cause.find("overlap"), std::string::npos);
      EXPECT_TRUE(e.diagnosis().granule_id == 5 || e.diagnosis().granule_id == 9);
      EXPECT_NE(e.diagnosis().contact.find("granule"), std::string::npos);
      EXPECT_FALSE(e.diagnosis().hint.empty());
    }
  }
  {
    System s(open_config(1e-3, {0, 0, 0}, {0.01, 0.01, 0.01}), two_materials(0.65, 0.5, 0.01));
    s.add_particle(3, 0, 1e-3, {0.005, 0.005, 0.005}, {3.0, 0, 0});
    try {
      s.run(10);
      FAIL() << "no error";
    } catch (const gt::SimulationError& e) {
      EXPECT_EQ(e.diagnosis().granule_id, 3);
      EXPECT_NE(e.diagnosis().cause.find("left the domain"), std::string::npos);
      EXPECT_GE(e.diagnosis().step, 1);
    }
  }
}

TEST(Sizes, TruncatedNormalIsReproducibleAndBounded) {
  const auto a = truncated_normal_diameters(20000, 3e-3, 0.025 * 3e-3, 7);
  const auto b = truncated_normal_diameters(20000, 3e-3, 0.025 * 3e-3, 7);
  const auto c = truncated_normal_diameters(20000, 3e-3, 0.025 * 3e-3, 8);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0, var = 0;
  for (double d : a) {
    EXPECT_GE(d, 0.95 * 3e-3);
    EXPECT_LE(d, 1.05 * 3e-3);
    mean += d;
  }
  mean /= a.size();
  for (double d : a) var += (d - mean) * (d - mean);
  const double sd = std::sqrt(var / a.size());
  EXPECT_NEAR(mean, 3e-3, 2e-6);
  // N(0,1) truncated at +-2 sigma has sd 0.880
  EXPECT_NEAR(sd / (0.025 * 3e-3), 0.880, 0.02);
}

TEST(Particles, RemoveAndAddKeepHistoryOfOthers) {
  System s = b1_system();
  s.run(20);
  const size_t n = s.particles().size();
  const long long victim = s.particles().id[123];
  const Vec3 hole = s.particles().x[123];
  const double r_hole = s.particles().radius[123];
  s.remove_particle(victim);
  s.step();
  EXPECT_EQ(s.particles().size(), n - 1);
  EXPECT_EQ(std::count(s.particles().id.begin(), s.particles().id.end(), victim), 0);
  s.add_particle(100000, 0, 0.9 * r_hole, hole);  // refill the hole with a smaller sphere
  s.run(5);
  EXPECT_EQ(s.particles().size(), n);
  EXPECT_NEAR(-dot(s.wall_force(1), s.wall(1).normal) / 7056.0, 1.0, 0.1);
}

// Overlaps beyond the pinch level (30 % of the radius) that stay below the limit are recorded, not hidden:
// two spheres pressed 35 % into each other, one wall contact at 40 %; by class, with the largest, its
// granule and where, and the energy dissipated in them.
TEST(Pinches, AreRecordedBelowTheLimitByClassWithTheLargest) {
  auto mats = gt::dem::testing::two_materials(0.5, 0.0, 0.0);
  gt::dem::SystemConfig cfg = gt::dem::testing::open_config(1e-7, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  cfg.guards.max_overlap_fraction = 0.5;
  gt::dem::System sys(cfg, mats);
  const double r = 0.002;
  sys.add_particle(0, 0, r, {0, 0, 0});
  sys.add_particle(1, 0, r, {2 * r - 0.35 * r, 0, 0});
  const int lid = sys.add_wall(gt::dem::Wall::plane({0, 0.004, 0}, {0, -1, 0}, 1, "lid"));
  sys.add_particle(2, 0, r, {0, 0.004 - r + 0.4 * r, 0.005});
  EXPECT_EQ(sys.pinches().contact_steps(), 0);
  sys.step();
  const gt::dem::Pinches& p = sys.pinches();
  EXPECT_EQ(p.contact_steps(), 2);
  EXPECT_NEAR(p.max_fraction(), 0.4, 1e-3);
  ASSERT_EQ(p.classes.size(), 2u);
  EXPECT_EQ(p.classes[0].contact_steps, 1);
  EXPECT_NEAR(p.classes[0].max_fraction, 0.35, 1e-3);
  EXPECT_EQ(p.classes[0].granule, 0);
  EXPECT_EQ(p.classes[0].partner, 1);
  EXPECT_EQ(p.largest_class(), 1 + lid);
  EXPECT_EQ(p.classes[1].granule, 2);
  EXPECT_EQ(p.classes[1].partner, -1);
  EXPECT_EQ(p.classes[1].step, 1);
  EXPECT_NEAR(p.classes[1].position.z, 0.005, 1e-6);
  // the pinch's z bin holds both (the box's z range in 40 bins: z = 0 and 0.005 m)
  EXPECT_EQ(p.axial[static_cast<size_t>(p.bin(0.0))], 1);
  EXPECT_EQ(p.axial[static_cast<size_t>(p.bin(0.005))], 1);
  // both contacts push apart with damping (e = 0.5): the pinches dissipate, and no more than the ledger has
  EXPECT_GT(p.classes[0].dissipated, 0.0);
  EXPECT_GT(p.classes[1].dissipated, 0.0);
  EXPECT_LE(p.classes[0].dissipated, sys.ledger().class_dissipated(0) * (1 + 1e-12));
  EXPECT_LE(p.classes[1].dissipated, sys.ledger().class_dissipated(1 + lid) * (1 + 1e-12));
  // and a run past the limit still stops, also with a limit below the pinch level
  cfg.guards.max_overlap_fraction = 0.2;
  cfg.guards.pinch_overlap_fraction = 0.1;
  gt::dem::System stop(cfg, mats);
  stop.add_particle(0, 0, r, {0, 0, 0});
  stop.add_particle(1, 0, r, {2 * r - 0.25 * r, 0, 0});
  EXPECT_THROW(stop.step(), gt::SimulationError);
}

// The guards are checked: a limit or pinch level beyond 1, no energy tolerance.
TEST(Pinches, GuardsOutsideTheirRangesAreRefused) {
  auto mats = gt::dem::testing::two_materials(0.5, 0.0, 0.0);
  gt::dem::SystemConfig cfg = gt::dem::testing::open_config(1e-7, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
  gt::dem::System sys(cfg, mats);
  EXPECT_THROW(sys.set_guards({.max_overlap_fraction = 1.5}), std::invalid_argument);
  EXPECT_THROW(sys.set_guards({.pinch_overlap_fraction = 0.0}), std::invalid_argument);
  EXPECT_THROW(sys.set_guards({.max_energy_error = 0.0}), std::invalid_argument);
  sys.set_guards({.max_overlap_fraction = 0.6, .pinch_overlap_fraction = 0.6, .max_energy_error = 1e-6});
  EXPECT_EQ(sys.guards().pinch_overlap_fraction, 0.6);
}

// Energy from no source stops the run: two spheres meet head on (4 m/s, Hertz contact time about 28 us).
// With a time step of a third of the contact time velocity Verlet's energy error is several per cent of
// the energy: the run stops with that diagnosis at the first contact step, long before any overlap limit
// or NaN. At 0.2 Rayleigh times (2 us, the case-file default) the same collision runs through; so does the
// coarse one with the guard relaxed to its bound.
TEST(EnergyGuard, StopsWhenTheIntegratorMakesEnergy) {
  auto mats = gt::dem::testing::two_materials(1.0, 0.0, 0.0);
  const double r = 0.002;
  auto collide = [&](double dt, double tolerance) {
    gt::dem::SystemConfig cfg = gt::dem::testing::open_config(dt, {-0.01, -0.01, -0.01}, {0.01, 0.01, 0.01});
    cfg.gravity = {};
    cfg.guards.max_energy_error = tolerance;
    gt::dem::System sys(cfg, mats);
    sys.add_particle(0, 0, r, {-r - 1e-5, 0, 0}, {2.0, 0, 0});
    sys.add_particle(1, 0, r, {r + 1e-5, 0, 0}, {-2.0, 0, 0});
    for (double t = 0; t < 2e-4; t += dt) sys.step();
    return sys.ledger().kinetic;
  };
  try {
    collide(1e-5, 0.02);
    ADD_FAILURE() << "no stop";
  } catch (const gt::SimulationError& e) {
    EXPECT_NE(std::string(e.what()).find("energy from no source"), std::string::npos) << e.what();
    EXPECT_EQ(e.diagnosis().step, 1);
  }
  const double ke0 = 2 * 0.5 * (1150.0 * 4.0 / 3.0 * 3.141592653589793 * r * r * r) * 4.0;
  EXPECT_NEAR(collide(2e-6, 0.02), ke0, 3e-3 * ke0);  // elastic: the energy comes back
  EXPECT_NO_THROW(collide(1e-5, 1.0));
}

TEST(ServoWall, StopsAtItsSeatAndItsTravelLimitExactly) {
  // No granules: the plate pushes with v_max toward the granule side until its seat, then stays there; with
  // the target force reversed by a granule it would retreat to its travel limit. Offsets along the normal
  // (0, 0, -1): -z.
  System s(open_config(1e-5), two_materials(0.5, 0.3, 0.0));
  const int w = s.add_wall(Wall::plane({0, 0, 0.1}, {0, 0, -1}, 1, "plate")
                               .with_servo(100.0, 0.5)
                               .with_servo_stops(-0.1, -0.09993));  // seat at z = 0.09993 m
  // one sphere far away keeps the System non-empty
  s.add_particle(0, 0, 0.001, {0.5, 0.5, -0.5});
  for (int k = 0; k < 40; ++k) s.step();  // 40 steps of 5 um: it would pass the seat after 14
  EXPECT_DOUBLE_EQ(s.wall(w).point.z, 0.09993);
  EXPECT_EQ(s.wall(w).velocity.z, 0.0);
  EXPECT_THROW(Wall::plane({0, 0, 0.1}, {0, 0, -1}, 1).with_servo(1.0, 1.0).with_servo_stops(-0.09, 0.0),
               std::invalid_argument);
}

// A plane wall's mask (Wall::Mask): the plane acts only where the foot of the centre is outside
// outside_radius at y > 0, the centre's z is at most max_z and the foot's |x| at most max_abs_x (the hopper's
// back and front walls span the window's chord: a granule in a groove beside the window is not in the
// hopper). A sphere 0.2 mm into the plane z = 0.01 (normal -z) feels it only inside all three.
TEST(WallMask, ActsOnlyInsideRadiusZAndHalfWidth) {
  auto force_on = [](Vec3 x, double max_z) {
    System s(open_config(1e-7), two_materials(0.5, 0.3, 0.0));
    Wall w = Wall::plane({0, 0, 0.01}, {0, 0, -1}, 1, "front");
    w.mask = {.outside_radius = 0.015, .max_z = max_z, .max_abs_x = 0.01};
    s.add_wall(w);
    s.add_particle(1, 0, 0.0015, x);
    s.step();
    return std::abs(s.wall_force(0).z);
  };
  const double z = 0.0087;
  EXPECT_GT(force_on({0.0, 0.016, z}, 0.01), 0.0);     // above the bore, within the chord: acts
  EXPECT_EQ(force_on({0.012, 0.0125, z}, 0.01), 0.0);  // |x| beyond the half chord (rho 0.0173): not
  EXPECT_EQ(force_on({0.0, 0.012, z}, 0.01), 0.0);     // inside the radius: not
  EXPECT_EQ(force_on({0.0, 0.016, z}, 0.008), 0.0);    // the centre beyond max_z: not
}
