// SPDX-License-Identifier: MIT
// The analytic screw and barrel as DEM walls (feed::add_screw_barrel, the engine's AnalyticWalls): a granule
// on the turning root spins up to rolling without slip, the torque of a flank contact obeys the helicoid
// identity M_z = -c F_z, the energy ledger closes in a short screw run (and the torque work equals the drive
// work), and the trajectory is bitwise the same for 1 and 2 threads.
#include <gtest/gtest.h>

#include <omp.h>
#include "support/screw_test_stand.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <numbers>
#include <vector>

#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/feed/screw_geometry.hpp"
#include "granutherm/feed/screw_walls.hpp"

using namespace gt::dem;
using namespace gt::feed;

namespace {

// The shared test-stand screw, shortened to 90 mm; right-handed (omega < 0 about +z).
ScrewParams stand(double speed_rev_s, double z_end = 0.09) {
  return gt::test::screw_test_stand(speed_rev_s, z_end);
}

MaterialTable materials(double mu, double mur) {
  MaterialTable m;
  const int g = m.add({"granule", 1150.0, 6e8, 0.43, 5e7});
  const int w = m.add({"steel", 7850.0, 6e8, 0.43, 5e7});
  m.set_pair(g, g, {0.65, mu, mur});
  m.set_pair(g, w, {0.65, mu, mur});
  m.set_pair(w, w, {0.65, mu, mur});
  return m;
}

SystemConfig config(double dt, Vec3 gravity) {
  SystemConfig c;
  c.box.lo = {-0.02, -0.02, -0.01};
  c.box.hi = {0.02, 0.02, 0.12};
  c.gravity = gravity;
  c.dt = dt;
  c.skin = 2e-4;
  return c;
}

Eigen::Vector3d E(const Vec3& v) {
  return {v.x, v.y, v.z};
}

// Touching contacts of a sphere at screw angle phi.
WallContacts touching(const ScrewBarrelGeometry& g, const Vec3& x, double r, double phi) {
  WallContacts wc;
  g.query(E(x), r, phi, wc, 0.0);
  return wc;
}

// Pins particle i: no translation (1/m = 0), optionally no rotation (1/I = 0). The contact law still uses
// the real mass for its damping.
void pin(System& s, int i, bool rotation_too) {
  Particles& p = s.particles_mutable();
  p.inv_mass[i] = 0.0;
  if (rotation_too) p.inv_inertia[i] = 0.0;
}

}  // namespace

// A granule held at a fixed centre (translation pinned, rotation free) pressed onto the turning root with a
// fixed overlap, mid-channel (no flight, no barrel contact), gravity off. Friction turns the granule until
// the tangential relative velocity at the contact vanishes: the end state is rolling without slip on the
// root, omega_g x (c - x) = Omega_s x c, i.e. omega_g,z = -Omega_s x_c / c_ri (a gear pair, the granule
// turning the other way). Rolling resistance (CDT, mu_r < mu) is then balanced by a static tangential spring
// force (stick), so it does not change the end state. Spin-up time ~ I omega / (mu F_n c_ri) ~ 0.1 ms.
TEST(ScrewWall, GranuleOnTheRootSpinsUpToRollingWithoutSlip) {
  const ScrewBarrelGeometry g(stand(5.0));
  System s(config(1e-6, {0, 0, 0}), materials(0.5, 0.01));
  const ScrewWalls sw = add_screw_barrel(s, g, {1, 1, 1, 1});
  const double r = 1.5e-3, delta0 = 1e-6;
  const double z0 = g.screw().z_start_m - g.c() * g.screw().flight_phase_rad;  // flight centre at lab angle 0
  const Vec3 x{g.root_radius() + r - delta0, 0.0, z0 + 1.5 * g.screw().lead_m};  // mid-channel, one lead on
  {
    const WallContacts wc = touching(g, x, r, 0.0);
    ASSERT_EQ(wc.size, 1);
    ASSERT_EQ(wc.items[0].surface, SurfaceId::screw_root);
  }
  const int i = s.add_particle(1, 0, r, x);
  pin(s, i, false);
  s.run(3000);  // 3 ms: the flight moves t N * 3 ms = 0.45 mm towards the granule, 12 mm away
  const Particles& p = s.particles();
  const WallContacts wc = touching(g, p.x[0], r, s.analytic_phase());
  ASSERT_EQ(wc.size, 1);
  EXPECT_EQ(wc.items[0].surface, SurfaceId::screw_root);
  const Vec3 en{wc.items[0].normal.x(), wc.items[0].normal.y(), wc.items[0].normal.z()};
  const double delta = -wc.items[0].gap, cri = r - 0.5 * delta;
  const Vec3 c = p.x[0] - cri * en;
  const Vec3 Omega{0, 0, g.omega()};
  const Vec3 v_root = cross(Omega, c);
  const Vec3 v_granule = cross(p.omega[0], c - p.x[0]);
  const double slip = norm(v_granule - v_root);
  std::printf(
      "root spin-up: |v_root| %.6f m/s, slip %.3e m/s, omega_z %.6f rad/s (expected %.6f), residual %.3e J "
      "of drive work %.3e J\n",
      norm(v_root), slip, p.omega[0].z, -g.omega() * c.x / cri, s.ledger().residual(),
      s.ledger().wall_work[sw.screw_root]);
  EXPECT_GT(norm(v_root), 0.3);  // |Omega| R_s = 0.31 m/s
  EXPECT_LT(slip, 1e-4 * norm(v_root)) << "slip " << slip << " m/s";
  EXPECT_NEAR(p.omega[0].z, -g.omega() * c.x / cri, 1e-4 * std::abs(g.omega() * c.x / cri));
  // the spin-up took energy from the root only, and the ledger closes
  EXPECT_GT(s.ledger().wall_work[sw.screw_root], 0.0);
  EXPECT_EQ(s.ledger().wall_work[sw.screw_flight], 0.0);
  EXPECT_EQ(s.ledger().wall_work[sw.barrel], 0.0);
  // (the O(dt^2) boundary term of velocity Verlet; 9e-5 of the drive work here)
  EXPECT_LT(std::abs(s.ledger().residual()), 1e-3 * s.ledger().wall_work[sw.screw_root]);
  EXPECT_EQ(s.analytic_missed_contacts(), 0);
}

// Frictionless granule pinned (no translation, no rotation) against the push flank at mid depth. The force
// is normal to the flank, n = (e_z - (c / rho) e_theta) / |.| at the foot (helicoid z = z0 + c theta), and
// its line of action passes through the foot, so the torque of the granule on the screw about z is
// M_z = rho f_theta = -c f_z for any radius and overlap: the helicoid transmits torque and axial thrust in
// the ratio of its lead / 2 pi. Checked against wall_torque and wall_force of the flight wall, with the
// direction of the force against the geometry's normal and its magnitude against Hertz.
TEST(ScrewWall, FlankTorqueEqualsLeadOverTwoPiTimesAxialForce) {
  const ScrewBarrelGeometry g(stand(0.01));  // slow: the flank moves 0.3 mm/s into the pinned granule
  System s(config(1e-6, {0, 0, 0}), materials(0.0, 0.0));
  const ScrewWalls sw = add_screw_barrel(s, g, {1, 1, 1, 1});
  const double r = 1.25e-3, delta0 = 2e-6;
  const double z0 = g.screw().z_start_m - g.c() * g.screw().flight_phase_rad;
  const double rho = g.root_radius() + 0.5 * g.screw().channel_depth_m;
  // the push flank faces +z; start one sphere radius beyond it and solve for distance = r - delta0
  Vec3 x{rho, 0.0, z0 + g.screw().lead_m + g.flight_half_axial_width() + r};
  for (int it = 0; it < 20; ++it) {
    const WallContacts wc = [&] {
      WallContacts o;
      g.query(E(x), r, 0.0, o, 1e-3);
      return o;
    }();
    const WallContact* f = nullptr;
    for (const WallContact& c : wc)
      if (c.surface == SurfaceId::screw_flight_flank_push) f = &c;
    ASSERT_NE(f, nullptr);
    x.z += (r - delta0 - f->distance) / f->normal.z();
  }
  {
    const WallContacts wc = touching(g, x, r, 0.0);
    ASSERT_EQ(wc.size, 1);
    ASSERT_EQ(wc.items[0].surface, SurfaceId::screw_flight_flank_push);
  }
  const int i = s.add_particle(1, 0, r, x);
  pin(s, i, true);
  s.run(200);
  const WallContacts wc = touching(g, s.particles().x[0], r, s.analytic_phase());
  ASSERT_EQ(wc.size, 1);
  const Vec3 n{wc.items[0].normal.x(), wc.items[0].normal.y(), wc.items[0].normal.z()};
  const Vec3 F = s.wall_force(sw.screw_flight);  // force of the granule on the flight
  const double Mz = s.wall_torque(sw.screw_flight, {0, 0, 1}, {0, 0, 0});
  ASSERT_GT(norm(F), 0.0);
  const double rho_f = std::hypot(wc.items[0].point.x(), wc.items[0].point.y());
  const double E1 = 2.0 * 6e8 * 1.43, estar = 1.0 / (2.0 * (1 - 0.43 * 0.43) / E1);
  const double delta = -wc.items[0].gap, f_hertz = 4.0 / 3.0 * estar * std::sqrt(r * delta) * delta;
  std::printf(
      "flank: M_z %.9e N m, -c F_z %.9e N m (rel. diff %.2e), |F + |F| n| / |F| %.2e, |F| %.6e N, Hertz "
      "%.6e N\n",
      Mz, -g.c() * F.z, std::abs(Mz + g.c() * F.z) / std::abs(Mz), norm(F + norm(F) * n) / norm(F), norm(F),
      f_hertz);
  // direction: -n (the granule pushes the flank along -n)
  EXPECT_LT(norm(F + norm(F) * n), 1e-12 * norm(F));
  // the helicoid identity
  EXPECT_NEAR(Mz, -g.c() * F.z, 1e-10 * std::abs(Mz));
  // and the closed form M_z = F_n c / sqrt(1 + c^2 / rho_f^2) at the foot radius
  EXPECT_NEAR(Mz, norm(F) * g.c() / std::sqrt(1 + g.c() * g.c() / (rho_f * rho_f)), 1e-10 * std::abs(Mz));
  // magnitude: Hertz, F_n = 4/3 E* sqrt(R delta) delta (+ damping of the slow approach, ~5e-4 here)
  EXPECT_NEAR(norm(F), f_hertz, 2e-3 * norm(F));
  // no other wall is touched
  EXPECT_EQ(norm(s.wall_force(sw.screw_root)), 0.0);
  EXPECT_EQ(norm(s.wall_force(sw.barrel)), 0.0);
  // the drive power of the flank is -M_z omega > 0 (the screw pushes the granule)
  EXPECT_GT(-Mz * g.omega(), 0.0);
  EXPECT_EQ(s.analytic_missed_contacts(), 0);
}

namespace {

// n granules placed at random in the lower half of the annulus of a short screw section, not touching the
// walls or each other, with random velocities up to v (deterministic seed).
void fill_channel(System& s, const ScrewBarrelGeometry& g, int n, double r, double v, uint64_t seed,
                  double zlo, double zhi) {
  NormalSampler rng(seed);
  std::vector<Vec3> xs;
  const double rlo = g.root_radius() + r, rhi = g.bore_radius() - r;
  for (int tries = 0; static_cast<int>(xs.size()) < n && tries < 200000; ++tries) {
    const double th = -std::numbers::pi * (0.05 + 0.9 * rng.uniform());
    const double rho = rlo + (rhi - rlo) * rng.uniform();
    const Vec3 x{rho * std::cos(th), rho * std::sin(th), zlo + (zhi - zlo) * rng.uniform()};
    // a generous skin: the geometry's piece bounds assume the centre is outside the solid, so a centre
    // inside the flight is only reported with a skin of the order of the radius
    WallContacts wc;
    g.query(E(x), r, 0.0, wc, 2e-3);
    bool clear = true;
    for (const WallContact& c : wc) clear = clear && c.gap > 2e-5;
    if (!clear) continue;
    bool free = true;
    for (const Vec3& y : xs) free = free && norm(x - y) > 2 * r + 2e-5;
    if (!free) continue;
    xs.push_back(x);
  }
  ASSERT_EQ(static_cast<int>(xs.size()), n);
  for (int i = 0; i < n; ++i) {
    const Vec3 vi{v * (2 * rng.uniform() - 1), v * (2 * rng.uniform() - 1), v * (2 * rng.uniform() - 1)};
    s.add_particle(i, 0, r, xs[i], vi);
  }
}

}  // namespace

// 50 granules (d = 2.5 mm) in a 90 mm screw section, gravity -y, screw at 5 rev/s, 20000 steps (20 ms): the
// ledger closes, every partner is touched, and the torque work -int M_z omega dt of root and flight equals
// their drive work (the drum test's check, for the screw).
TEST(ScrewWall, LedgerClosesAndTorqueWorkEqualsDriveWork) {
  const ScrewBarrelGeometry g(stand(5.0));
  System s(config(1e-6, {0, -9.81, 0}), materials(0.5, 0.01));
  const ScrewWalls sw = add_screw_barrel(s, g, {1, 1, 1, 1});
  fill_channel(s, g, 50, 1.25e-3, 0.3, 7, 0.005, 0.085);
  double torque_work = 0.0, max_res = 0.0;
  for (int k = 0; k < 20000; ++k) {
    s.step();
    const double Mz = s.wall_torque(sw.screw_root, {0, 0, 1}, {0, 0, 0}) +
                      s.wall_torque(sw.screw_flight, {0, 0, 1}, {0, 0, 0});
    torque_work += -Mz * g.omega() * s.dt();
    max_res = std::max(max_res, std::abs(s.ledger().residual()));
  }
  const EnergyLedger& L = s.ledger();
  const double drive = L.wall_work[sw.screw_root] + L.wall_work[sw.screw_flight];
  std::printf(
      "screw run: drive work root %.6e J, flight %.6e J, barrel %.3e J; torque work %.6e J; residual "
      "%.3e J (max %.3e); dissipated %.6e J; missed %lld; rebuilds %lld\n",
      L.wall_work[sw.screw_root], L.wall_work[sw.screw_flight], L.wall_work[sw.barrel], torque_work,
      L.residual(), max_res, L.total_dissipated(), s.analytic_missed_contacts(), s.rebuild_count());
  ASSERT_GT(drive, 0.0);
  EXPECT_EQ(L.wall_work[sw.barrel], 0.0);  // fixed barrel: no work
  EXPECT_GT(L.dissipated[1 + sw.barrel][kTangentialSlip] + L.dissipated[1 + sw.barrel][kNormalHysteresis],
            0.0);
  EXPECT_GT(L.dissipated[1 + sw.screw_root][kTangentialSlip], 0.0);
  EXPECT_GT(L.dissipated[1 + sw.screw_flight][kNormalHysteresis] +
                L.dissipated[1 + sw.screw_flight][kDamping] +
                L.dissipated[1 + sw.screw_flight][kTangentialSlip],
            0.0);
  EXPECT_LT(max_res, 1e-3 * drive);
  EXPECT_NEAR(torque_work, drive, 0.02 * drive);
  EXPECT_EQ(s.analytic_missed_contacts(), 0);
}

// Trajectories, wall torques and the wall work of 1 and 2 threads agree bitwise; 2500 granules (the
// parallel path: the engine's serial threshold is 128), d = 1.5 mm, 300 steps.
TEST(ScrewWall, OneAndTwoThreadsAgreeBitwise) {
  const int saved = omp_get_max_threads();
  auto run = [](int threads) {
    omp_set_num_threads(threads);
    const ScrewBarrelGeometry g(stand(5.0, 0.11));
    System s(config(5e-7, {0, -9.81, 0}), materials(0.5, 0.01));
    add_screw_barrel(s, g, {1, 1, 1, 1});
    fill_channel(s, g, 2500, 0.75e-3, 0.3, 3, 0.002, 0.108);
    s.run(300);
    std::vector<double> out;
    const Particles& p = s.particles();
    for (size_t i = 0; i < p.size(); ++i)
      out.insert(out.end(), {static_cast<double>(p.id[i]), p.x[i].x, p.x[i].y, p.x[i].z, p.v[i].x, p.v[i].y,
                             p.v[i].z, p.omega[i].x, p.omega[i].y, p.omega[i].z});
    for (int w = 0; w < s.num_walls(); ++w) out.push_back(s.wall_torque(w, {0, 0, 1}, {0, 0, 0}));
    out.push_back(static_cast<double>(s.wall_slots()));
    return std::make_pair(out, s.ledger().total_wall_work());
  };
  const auto a = run(1), b = run(2);
  omp_set_num_threads(saved);
  ASSERT_EQ(a.first.size(), b.first.size());
  size_t diff = 0;
  for (size_t k = 0; k < a.first.size(); ++k)
    diff += std::memcmp(&a.first[k], &b.first[k], sizeof(double)) != 0;
  EXPECT_EQ(diff, 0u) << "1 and 2 threads differ";
  EXPECT_EQ(std::memcmp(&a.second, &b.second, sizeof(double)), 0) << a.second << " vs " << b.second;
}
