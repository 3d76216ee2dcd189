// SPDX-License-Identifier: MIT
// ContactConduction (explicit per-step contact conduction, LIGGGHTS-PUBLIC's rule) against hand-computed
// rates: two spheres (also across a periodic boundary), a sphere between a hot and an adiabatic wall, a
// 1-D chain between a hot and a cold wall against its series-resistance (lumped) steady state; enthalpy
// conservation; bitwise equality for 1 and 2 threads; temperatures follow the DEM's reordering by id.
// The spheres are made very dense (1e15 kg/m^3) so that contact forces do not move them measurably; the
// heat capacities are tiny so that the temperatures move within a few thousand steps.
#include <gtest/gtest.h>
#include <omp.h>

#include <cmath>
#include <cstring>
#include <numbers>
#include <vector>

#include "granutherm/coupling/contact_conduction.hpp"

namespace {

using gt::coupling::ContactConduction;
using gt::coupling::ContactConductionOptions;
using gt::dem::Vec3;
constexpr double kPi = std::numbers::pi;

// materials: 0 granule A, 1 granule B, 2 wall; all elastic alike (so wall and pair contacts balance)
gt::dem::MaterialTable heavy_materials() {
  gt::dem::MaterialTable m;
  m.add({"A", 1e15, 6e8, 0.43, 5e7});
  m.add({"B", 1e15, 6e8, 0.43, 5e7});
  m.add({"wall", 1e15, 6e8, 0.43, 5e7});
  for (int i = 0; i < 3; ++i)
    for (int j = i; j < 3; ++j) m.set_pair(i, j, {0.65, 0.5, 0.01});
  return m;
}

gt::dem::SystemConfig config(bool periodic_x = false) {
  gt::dem::SystemConfig c;
  c.box.lo = {periodic_x ? 0.0 : -0.02, -0.02, -0.02};
  c.box.hi = {periodic_x ? 0.01 : 0.02, 0.02, 0.02};
  c.box.periodic = {periodic_x, false, false};
  c.gravity = {0, 0, 0};
  c.dt = 1e-6;
  c.skin = 3e-4;
  return c;
}

// Radius of the circle where spheres R1, R2 at centre distance r intersect, squared (independent of
// the lens formula in the code): x = (r^2 + R1^2 - R2^2)/(2 r) from centre 1, a^2 = R1^2 - x^2.
double lens_radius2(double r, double R1, double R2) {
  const double x = (r * r + R1 * R1 - R2 * R2) / (2.0 * r);
  return R1 * R1 - x * x;
}
double kfac(double k1, double k2) {
  return 4.0 * k1 * k2 / (k1 + k2);
}

class TwoSpheres : public ::testing::TestWithParam<bool> {};

TEST_P(TwoSpheres, AnalyticRateAndEnthalpy) {
  const bool periodic = GetParam();
  gt::dem::System sys(config(periodic), heavy_materials());
  const double R1 = 1.5e-3, R2 = 1.2e-3, delta = 3e-5;
  // periodic: a near x = 0, b near x = L, touching through the boundary
  const Vec3 xa = periodic ? Vec3{0.5e-3, 0, 0} : Vec3{0, 0, 0};
  const Vec3 xb = periodic ? Vec3{0.01 + 0.5e-3 - (R1 + R2 - delta), 0, 0} : Vec3{R1 + R2 - delta, 0, 0};
  sys.add_particle(1, 0, R1, xa);
  sys.add_particle(2, 1, R2, xb);
  ContactConductionOptions o;
  o.conductivity = {0.25, 0.5, 50.0};
  o.heat_capacity = {1e-13, 2e-13, 500.0};
  ContactConduction heat(sys, o);
  heat.set_temperature(0, 300.0);
  heat.set_temperature(1, 400.0);
  const auto& p = sys.particles();
  auto temp_of = [&](long long id) { return heat.temperatures()[p.id[0] == id ? 0 : 1]; };
  auto cap_of = [&](long long id) { return p.mass[p.id[0] == id ? 0 : 1] * (id == 1 ? 1e-13 : 2e-13); };
  const double E0 = heat.thermal_energy_J();

  sys.step();
  heat.step(sys);
  ASSERT_EQ(sys.touching_pairs(), 1);
  // the rate of the first step, from the positions after it (the DEM step moved them by ~1e-19 m)
  Vec3 d = p.x[0] - p.x[1];
  if (periodic) d.x -= 0.01 * std::round(d.x / 0.01);
  const double r = norm(d);
  EXPECT_NEAR(r, R1 + R2 - delta, 1e-12);
  const double H = kfac(0.25, 0.5) * std::sqrt(kPi * lens_radius2(r, R1, R2));
  const double Q = H * (400.0 - 300.0);  // into sphere 1
  EXPECT_NEAR(temp_of(1), 300.0 + 1e-6 * Q / cap_of(1), 1e-10);
  EXPECT_NEAR(temp_of(2), 400.0 - 1e-6 * Q / cap_of(2), 1e-10);
  EXPECT_GT(temp_of(1) - 300.0, 1e-3);  // the check is not vacuous

  // 3000 steps: the difference decays as (1 - lambda)^n, lambda = H dt (1/C1 + 1/C2) (forward Euler),
  // close to exp(-H t (1/C1 + 1/C2)); the total m c_p T is conserved
  const double lambda = H * 1e-6 * (1.0 / cap_of(1) + 1.0 / cap_of(2));
  for (int k = 1; k < 3000; ++k) {
    sys.step();
    heat.step(sys);
  }
  const double diff = temp_of(2) - temp_of(1);
  EXPECT_NEAR(diff / 100.0, std::pow(1.0 - lambda, 3000), 1e-6);
  EXPECT_NEAR(diff / 100.0, std::exp(-lambda * 3000), 2e-3 * std::exp(-lambda * 3000) + 1e-9);
  EXPECT_GT(lambda * 3000, 0.5);
  EXPECT_NEAR(heat.thermal_energy_J(), E0, 1e-12 * E0);
  EXPECT_EQ(heat.wall_heat_J(), 0.0);
}

INSTANTIATE_TEST_SUITE_P(OpenAndPeriodic, TwoSpheres, ::testing::Values(false, true));

// Sphere between a hot bottom wall and an adiabatic top wall, equal overlaps: Q = H_w (T_w - T),
// H_w = 4 k k_w/(k + k_w) sqrt(pi (R^2 - (R - delta)^2)); the top wall conducts nothing.
TEST(ContactConduction, HotAndAdiabaticWalls) {
  gt::dem::System sys(config(), heavy_materials());
  const double R = 1.5e-3, delta = 2e-5;
  sys.add_wall(gt::dem::Wall::plane({0, 0, 0}, {0, 0, 1}, 2, "hot"));
  sys.add_wall(gt::dem::Wall::plane({0, 0, 2 * R - 2 * delta}, {0, 0, -1}, 2, "adiabatic"));
  sys.add_particle(1, 0, R, {0, 0, R - delta});
  ContactConductionOptions o;
  o.conductivity = {0.25, 0.25, 50.0};
  o.heat_capacity = {1e-13, 1e-13, 500.0};
  o.wall_temperature_K = {473.15, 0.0};
  ContactConduction heat(sys, o);
  const double C = sys.particles().mass[0] * 1e-13;
  const double E0 = heat.thermal_energy_J();
  sys.step();
  heat.step(sys);
  const double a2 = R * R - (R - delta) * (R - delta);
  const double Hw = kfac(0.25, 50.0) * std::sqrt(kPi * a2);
  EXPECT_NEAR(heat.temperatures()[0], 300.0 + 1e-6 * Hw * 173.15 / C, 1e-10);
  EXPECT_NEAR(heat.wall_heat_J(), 1e-6 * Hw * 173.15, 1e-12 * 1e-6 * Hw * 173.15);
  for (int k = 1; k < 2000; ++k) {
    sys.step();
    heat.step(sys);
  }
  // only the hot wall: T -> T_w as (1 - H_w dt/C)^n
  const double lam = Hw * 1e-6 / C;
  EXPECT_NEAR((473.15 - heat.temperatures()[0]) / 173.15, std::pow(1.0 - lam, 2000), 1e-6);
  EXPECT_GT(lam * 2000, 0.3);
  EXPECT_NEAR(heat.thermal_energy_J() - E0, heat.wall_heat_J(), 1e-12 * E0);
}

// N spheres in a line between a hot (x = 0) and a cold (x = L) wall; pair overlap delta_p, wall overlap
// delta_w = delta_p 2^(-1/3) so the Hertz forces balance and nothing moves. Lumped estimate at steady
// state: the contacts in series, Q = (T_h - T_c)/(2/H_w + (N - 1)/H_p), temperatures dropping Q/H_w at
// each wall and Q/H_p at each pair contact.
TEST(ContactConduction, ChainSteadyStateMatchesSeriesResistance) {
  const int N = 6;
  const double R = 1.5e-3, dp = 3e-5, dw = dp * std::pow(0.5, 1.0 / 3.0), Th = 400.0, Tc = 300.0;
  const double pitch = 2 * R - dp;
  const double L = (R - dw) * 2 + (N - 1) * pitch;
  gt::dem::System sys(config(), heavy_materials());
  sys.add_wall(gt::dem::Wall::plane({0, 0, 0}, {1, 0, 0}, 2, "hot"));
  sys.add_wall(gt::dem::Wall::plane({L, 0, 0}, {-1, 0, 0}, 2, "cold"));
  for (int i = 0; i < N; ++i) sys.add_particle(100 + i, 0, R, {R - dw + i * pitch, 0, 0});
  ContactConductionOptions o;
  o.conductivity = {0.25, 0.25, 50.0};
  o.heat_capacity = {1.3e-15, 1.3e-15, 500.0};
  o.wall_temperature_K = {Th, Tc};
  o.initial_temperature_K = Tc;
  ContactConduction heat(sys, o);
  const double E0 = heat.thermal_energy_J();
  const double Hp = kfac(0.25, 0.25) * std::sqrt(kPi * lens_radius2(pitch, R, R));
  const double Hw = kfac(0.25, 50.0) * std::sqrt(kPi * (R * R - (R - dw) * (R - dw)));
  const double Q = (Th - Tc) / (2.0 / Hw + (N - 1) / Hp);
  // slowest mode decays by ~1 - 4 sin^2(pi/(2(N+1))) H_p dt/C per step: ~0.2 % here, 20000 steps enough
  for (int k = 0; k < 20000; ++k) {
    sys.step();
    heat.step(sys);
  }
  ASSERT_EQ(sys.touching_pairs(), N - 1);
  const auto& p = sys.particles();
  EXPECT_NEAR(p.x[0].x, R - dw, 1e-12);  // did not move
  std::vector<double> T(N);
  for (int i = 0; i < N; ++i) T[p.id[i] - 100] = heat.temperatures()[i];
  EXPECT_NEAR(T[0], Th - Q / Hw, 1e-6);
  for (int i = 0; i + 1 < N; ++i) EXPECT_NEAR(T[i] - T[i + 1], Q / Hp, 1e-6) << i;
  EXPECT_NEAR(T[N - 1], Tc + Q / Hw, 1e-6);
  EXPECT_GT(Q / Hp, 5.0);  // the pair contacts carry most of the drop
  // energy: what came through the walls is what the spheres hold (round-off of 20000 updates)
  EXPECT_NEAR(heat.thermal_energy_J() - E0, heat.wall_heat_J(), 1e-10 * E0);
}

// LIGGGHTS' area_correction: with E_orig = E/8 for every material the overlap counts (8)^(2/3) = 4 times,
// for the pair (lens at r' = S - 4 delta) and the wall (A = pi (R^2 - (R - 4 delta)^2)); E_orig = E: no
// change.
TEST(ContactConduction, AreaCorrectionScalesTheOverlap) {
  const double R = 1.5e-3, dp = 2e-5, dw = dp * std::pow(0.5, 1.0 / 3.0);
  auto first_step = [&](double e_orig_factor) {
    gt::dem::System sys(config(), heavy_materials());
    sys.add_wall(gt::dem::Wall::plane({0, 0, 0}, {1, 0, 0}, 2, "hot"));
    sys.add_particle(1, 0, R, {R - dw, 0, 0});
    sys.add_particle(2, 0, R, {R - dw + 2 * R - dp, 0, 0});
    ContactConductionOptions o;
    o.conductivity = {0.25, 0.25, 50.0};
    o.heat_capacity = {1e-13, 1e-13, 500.0};
    o.wall_temperature_K = {400.0};
    if (e_orig_factor > 0)
      for (int m = 0; m < 3; ++m) o.youngs_modulus_original.push_back(e_orig_factor * 2 * 6e8 * 1.43);
    ContactConduction heat(sys, o);
    const auto& p = sys.particles();
    heat.set_temperature(p.id[0] == 1 ? 1 : 0, 350.0);  // sphere 2: between the wall's 400 K and sphere 1
    sys.step();
    heat.step(sys);
    const int i1 = p.id[0] == 1 ? 0 : 1;
    const double C = p.mass[i1] * 1e-13;
    return std::pair{(heat.temperatures()[i1] - 300.0) * C / 1e-6, heat.wall_heat_J() / 1e-6};  // W
  };
  const auto [q_off, w_off] = first_step(0.0);
  const auto [q_same, w_same] = first_step(1.0);
  const auto [q_soft, w_soft] = first_step(0.125);
  EXPECT_NEAR(q_same, q_off, 1e-9 * std::abs(q_off));
  EXPECT_NEAR(w_same, w_off, 1e-9 * w_off);
  // sphere 1 gets Q_wall + Q_pair(from sphere 2 at 350 K); compare the corrected split
  const double Hw = kfac(0.25, 50.0) * std::sqrt(kPi * (R * R - (R - 4 * dw) * (R - 4 * dw)));
  const double Hp = kfac(0.25, 0.25) * std::sqrt(kPi * lens_radius2(2 * R - 4 * dp, R, R));
  EXPECT_NEAR(w_soft, Hw * 100.0, 1e-9 * Hw * 100.0);
  EXPECT_NEAR(q_soft, Hw * 100.0 + Hp * 50.0, 1e-6 * (Hw * 100.0 + Hp * 50.0));
  EXPECT_GT(w_soft, 1.9 * w_off);  // sqrt of ~4 x the area
}

// A small bed (lattice with overlaps, mixed radii, a hot floor, random start temperatures), the passes
// forced parallel: 1 and 2 threads give bitwise identical temperatures; the start temperatures, set by
// id before the first step, follow the spheres through the DEM's reordering.
std::vector<double> run_bed(int threads, long long steps, bool conduct) {
  omp_set_num_threads(threads);
  gt::dem::MaterialTable m;
  m.add({"g", 1e9, 6e8, 0.43, 5e7});  // dense: the lattice's overlaps relax slowly
  m.add({"w", 1e9, 6e8, 0.43, 5e7});
  m.set_pair(0, 0, {0.65, 0.5, 0.01});
  m.set_pair(0, 1, {0.65, 0.25, 0.01});
  m.set_pair(1, 1, {0.65, 0.25, 0.01});
  gt::dem::SystemConfig c = config();
  c.gravity = {0, 0, -9.81};
  c.dt = 1e-6;
  gt::dem::System sys(c, m);
  sys.add_wall(gt::dem::Wall::plane({0, 0, 0}, {0, 0, 1}, 1, "floor"));
  long long id = 1000;
  // reversed insertion order (z, y, x descending), so the first rebuild reorders the spheres
  for (int iz = 5; iz >= 0; --iz)
    for (int iy = 5; iy >= 0; --iy)
      for (int ix = 5; ix >= 0; --ix) {
        const double r = 1.5e-3 * (1.0 + 0.02 * ((ix * 7 + iy * 3 + iz * 5) % 5 - 2));
        sys.add_particle(id++, 0, r, {ix * 2.95e-3, iy * 2.95e-3, 1.49e-3 + iz * 2.95e-3});
      }
  ContactConductionOptions o;
  o.conductivity = {conduct ? 0.25 : 0.0, 50.0};
  o.heat_capacity = {1e-6, 500.0};
  o.wall_temperature_K = {473.15};
  o.parallel_min = 0;
  ContactConduction heat(sys, o);
  const auto& p = sys.particles();
  for (size_t i = 0; i < p.size(); ++i) heat.set_temperature(static_cast<int>(i), 300.0 + (p.id[i] % 17));
  for (long long k = 0; k < steps; ++k) {
    sys.step();
    heat.step(sys);
  }
  std::vector<double> by_id(p.size());
  for (size_t i = 0; i < p.size(); ++i) by_id[p.id[i] - 1000] = heat.temperatures()[i];
  by_id.push_back(heat.wall_heat_J());  // the last entry: the heat from the walls (summed per block)
  omp_set_num_threads(1);
  return by_id;
}

TEST(ContactConduction, FollowsReorderingById) {
  std::vector<double> T = run_bed(1, 3, false);  // k = 0: nothing conducts, walls included
  EXPECT_EQ(T.back(), 0.0);
  T.pop_back();
  for (size_t k = 0; k < T.size(); ++k) EXPECT_EQ(T[k], 300.0 + static_cast<double>((1000 + k) % 17)) << k;
}

TEST(ContactConduction, OneAndTwoThreadsBitwiseEqual) {
  const std::vector<double> t1 = run_bed(1, 300, true), t2 = run_bed(2, 300, true);
  ASSERT_EQ(t1.size(), t2.size());
  EXPECT_EQ(std::memcmp(&t1.back(), &t2.back(), sizeof(double)), 0)
      << "wall heat " << t1.back() << " vs " << t2.back();
  EXPECT_GT(t1.back(), 0.0);
  double moved = 0.0;
  for (size_t k = 0; k + 1 < t1.size(); ++k) {
    EXPECT_EQ(t1[k], t2[k]) << k;
    moved = std::max(moved, std::abs(t1[k] - (300.0 + static_cast<double>((1000 + k) % 17))));
  }
  EXPECT_GT(moved, 1e-3);
}

TEST(ContactConduction, RejectsBadOptions) {
  gt::dem::System sys(config(), heavy_materials());
  sys.add_particle(1, 0, 1.5e-3, {0, 0, 0});
  ContactConductionOptions o;
  o.conductivity = {0.25, 0.25};  // one short
  o.heat_capacity = {1.0, 1.0, 1.0};
  EXPECT_THROW(ContactConduction(sys, o), std::invalid_argument);
  o.conductivity = {0.25, 0.25, 50.0};
  o.heat_capacity = {0.0, 1.0, 1.0};  // granule material without heat capacity
  EXPECT_THROW(ContactConduction(sys, o), std::invalid_argument);
}

}  // namespace
