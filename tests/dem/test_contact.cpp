// SPDX-License-Identifier: MIT
// Normal contact laws: Hertz force-overlap, hysteretic restitution, energy conservation, time-step rule.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <sstream>
#include <string>

#include "dem_test_util.hpp"
#include "granutherm/dem/material.hpp"
#include "granutherm/dem/system.hpp"

using namespace gt::dem;
using gt::dem::testing::open_config;
using gt::dem::testing::two_materials;

namespace {

constexpr double kR = 1.5e-3;

// Two equal spheres approaching head-on along x with relative speed v; returns (v_after / v_before).
double head_on_cor(ContactModel model, double e, double v, double dt) {
  SystemConfig c = open_config(dt);
  c.model = model;
  System s(c, two_materials(e, 0.5, 0.0));
  const double gap = 0.2 * kR;
  s.add_particle(1, 0, kR, {-kR - gap, 0, 0}, {0.5 * v, 0, 0});
  s.add_particle(2, 0, kR, {kR + gap, 0, 0}, {-0.5 * v, 0, 0});
  const double tmax = 20.0 * gap / v + 1e-3;
  while (s.time() < tmax) s.step();
  const auto& p = s.particles();
  const int a = p.id[0] == 1 ? 0 : 1, b = 1 - a;
  return (p.v[b].x - p.v[a].x) / v;
}

}  // namespace

TEST(HertzMindlin, ForceEqualsClosedFormForStaticOverlap) {
  const MaterialTable mats = two_materials(1.0, 0.5, 0.0);  // e = 1: no damping
  const Material& m = mats[0];
  const double estar = m.youngs_modulus() / (2.0 * (1.0 - m.poisson_ratio * m.poisson_ratio));
  const double r1 = 1.4e-3, r2 = 1.6e-3, rstar = r1 * r2 / (r1 + r2);
  for (double frac : {1e-3, 1e-2, 5e-2}) {
    SystemConfig c = open_config(1e-9);
    c.model.rolling = RollingModel::none;
    System s(c, mats);
    const double delta = frac * r1;
    s.add_particle(1, 0, r1, {0, 0, 0});
    s.add_particle(2, 0, r2, {r1 + r2 - delta, 0, 0});
    s.step();  // forces at the positions after one (tiny) step
    const auto& p = s.particles();
    const double d_now = r1 + r2 - norm(p.x[1] - p.x[0]);
    const double expected = 4.0 / 3.0 * estar * std::sqrt(rstar) * std::pow(d_now, 1.5);
    const int i1 = p.id[0] == 1 ? 0 : 1;
    EXPECT_NEAR(-p.force[i1].x, expected, 1e-12 * expected) << "overlap fraction " << frac;
    EXPECT_NEAR(p.force[1 - i1].x, expected, 1e-12 * expected);
  }
}

TEST(Hysteretic, RestitutionEqualsEForImpactSpeeds) {
  ContactModel model;
  model.normal = NormalLaw::hysteretic;
  model.rolling = RollingModel::none;
  const MaterialTable mats = two_materials(0.65, 0.5, 0.0);
  const TimeStepInfo ts = compute_time_step(mats, {0}, {1}, kR, model);
  // The linear law's COR is speed independent; the time discretisation error depends on where in a step
  // the contact starts and ends. Measured: within 1.1 % at the default 0.2 T_R, within 0.2 % at 0.1 T_R.
  for (double v : {0.1, 0.3, 0.5, 1.0, 2.0, 3.0, 5.0}) {
    EXPECT_NEAR(head_on_cor(model, 0.65, v, ts.chosen_s), 0.65, 0.015 * 0.65) << "default dt, v = " << v;
    EXPECT_NEAR(head_on_cor(model, 0.65, v, 0.5 * ts.chosen_s), 0.65, 0.01 * 0.65) << "dt/2, v = " << v;
  }
}

TEST(Hysteretic, WallImpactRestitutionAndLoopDissipation) {
  ContactModel model;
  model.normal = NormalLaw::hysteretic;
  model.rolling = RollingModel::none;
  const MaterialTable mats = two_materials(0.5, 0.5, 0.0);
  const TimeStepInfo ts = compute_time_step(mats, {0}, {1}, kR, model);
  SystemConfig c = open_config(ts.chosen_s);
  c.model = model;
  System s(c, mats);
  s.add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, 1, "floor"));
  s.add_particle(1, 0, kR, {0, 0, kR + 1e-5}, {0, 0, -1.0});
  while (s.time() < 2e-4) s.step();
  EXPECT_NEAR(s.particles().v[0].z, 0.5, 0.005);
  const double ke0 = 0.5 * s.particles().mass[0];
  // all loss is normal hysteresis against the floor: (1 - e^2) of the impact energy
  EXPECT_NEAR(s.ledger().dissipated[1][kNormalHysteresis], 0.75 * ke0, 0.01 * 0.75 * ke0);
}

// contact.hysteretic_loading: tabor. A fully plastic contact carries Tabor's mean pressure p = 3 Y over the
// truncation area pi a^2, a^2 = 2 R* delta (Johnson, Contact Mechanics, 1985, section 6.1): F = 6 pi R* Y
// delta on first loading, between two unequal spheres and against a wall (R* = R); EDEM's K1 = 5 R* Y carries
// the mean pressure 5 Y / (2 pi) = 0.80 Y there.
TEST(Hysteretic, TaborLoadingCarriesThreeYOverTheTruncationArea) {
  const double Y = 7e7;
  const MaterialTable mats = two_materials(0.65, 0.5, 0.0, Y);
  for (const double factor : {ContactModel::kTaborLoadingFactor, ContactModel::kEdemLoadingFactor}) {
    const double p_mean =
        factor == ContactModel::kTaborLoadingFactor ? 3.0 * Y : 5.0 * Y / (2.0 * std::numbers::pi);
    SystemConfig c = open_config(1e-10);
    c.model.normal = NormalLaw::hysteretic;
    c.model.rolling = RollingModel::none;
    c.model.loading_factor = factor;
    System s(c, mats);
    s.add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, 1, "floor"));
    const double r1 = 1.4e-3, r2 = 1.6e-3, d = 0.02 * r1, dw = 0.03 * r2;
    s.add_particle(1, 0, r1, {0, 0, 0.01});
    s.add_particle(2, 0, r2, {r1 + r2 - d, 0, 0.01});
    s.add_particle(3, 0, r2, {0.005, 0, r2 - dw});
    s.step();  // the forces at the positions after one (tiny) step
    const auto& p = s.particles();
    auto at = [&](long long id) {
      for (size_t i = 0; i < p.size(); ++i)
        if (p.id[i] == id) return i;
      return p.size();
    };
    const size_t a = at(1), b = at(2), w = at(3);
    const double rstar = r1 * r2 / (r1 + r2);
    const double d_now = r1 + r2 - norm(p.x[b] - p.x[a]);
    EXPECT_NEAR(p.force[b].x / (std::numbers::pi * 2.0 * rstar * d_now), p_mean, 1e-9 * p_mean) << factor;
    const double dw_now = r2 - p.x[w].z;
    EXPECT_NEAR(p.force[w].z / (std::numbers::pi * 2.0 * r2 * dw_now), p_mean, 1e-9 * p_mean) << factor;
  }
}

// A checkpoint keeps the loading factor: a run restored under the other law is refused, naming it.
TEST(Hysteretic, CheckpointRefusesTheOtherLoadingStiffness) {
  const MaterialTable mats = two_materials(0.65, 0.5, 0.0, 7e7);
  SystemConfig c = open_config(1e-7);
  c.model.normal = NormalLaw::hysteretic;
  c.model.loading_factor = ContactModel::kTaborLoadingFactor;
  System tabor(c, mats);
  tabor.add_particle(1, 0, kR, {0, 0, 0});
  std::ostringstream o(std::ios::binary);
  tabor.save_checkpoint(o);
  c.model.loading_factor = ContactModel::kEdemLoadingFactor;
  System edem(c, mats);
  std::istringstream in(o.str(), std::ios::binary);
  try {
    edem.restore_checkpoint(in);
    ADD_FAILURE() << "restored a tabor checkpoint into an edem System";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("config.model.loading_factor"), std::string::npos) << e.what();
  }
  c.model.loading_factor = ContactModel::kTaborLoadingFactor;
  System again(c, mats);
  std::istringstream in2(o.str(), std::ios::binary);
  EXPECT_NO_THROW(again.restore_checkpoint(in2));
}

TEST(HertzMindlin, ElasticCollisionEnergyErrorShrinksWithDtSquared) {
  const MaterialTable mats = two_materials(1.0, 0.0, 0.0);  // no damping, no friction
  ContactModel model;
  model.rolling = RollingModel::none;
  const TimeStepInfo ts = compute_time_step(mats, {0}, {1}, kR, model);
  // relative kinetic-energy error after a complete head-on collision (velocity Verlet)
  // averaged over 8 contact-onset phases within a step (a single collision's error depends on the phase)
  auto energy_error = [&](double dt, double v) {
    double sum = 0.0;
    for (int k = 0; k < 8; ++k) {
      SystemConfig c = open_config(dt);
      c.model = model;
      System s(c, mats);
      const double gap = 1e-5 + 0.5 * v * dt * k / 8.0;
      s.add_particle(1, 0, kR, {-kR - gap, 0, 0}, {0.5 * v, 0, 0});
      s.add_particle(2, 0, kR, {kR + gap, 0, 0}, {-0.5 * v, 0, 0});
      s.step();
      const double e0 = s.ledger().kinetic;
      while (s.time() < 1e-4 / v + 2e-4) s.step();
      EXPECT_EQ(s.touching_pairs(), 0);
      sum += std::abs(s.ledger().kinetic - e0) / e0;
    }
    return sum / 8.0;
  };
  for (double v : {0.1, 1.0, 5.0}) {
    const double e1 = energy_error(ts.chosen_s, v), e2 = energy_error(0.5 * ts.chosen_s, v);
    const double e4 = energy_error(0.25 * ts.chosen_s, v);
    EXPECT_LT(e1, 1.5e-3) << "v = " << v;  // measured 2e-4 .. 1e-3 at the default 0.2 T_R
    EXPECT_LT(e4, 1e-4) << "v = " << v;    // 1e-4 is reached at 0.05 T_R
    EXPECT_GT(e1 / e2, 1.5) << "v = " << v;
    EXPECT_GT(e1 / e4, 10.0) << "v = " << v;  // dt^2 would be 16 over a factor 4 in dt
    std::printf("post-collision energy error, v = %g m/s: %.3e (dt) %.3e (dt/2) %.3e (dt/4)\n", v, e1, e2,
                e4);
  }
}

TEST(HertzMindlin, RestitutionRecoveredFromDamping) {
  ContactModel model;
  model.rolling = RollingModel::none;
  const TimeStepInfo ts = compute_time_step(two_materials(0.65, 0.5, 0.0), {0}, {1}, kR, model);
  // LIGGGHTS' damping gives e exactly only in the linearised limit; Hertz is within a few percent
  const double cor = head_on_cor(model, 0.65, 1.0, ts.chosen_s);
  EXPECT_NEAR(cor, 0.65, 0.05);
}

TEST(TimeStep, RayleighMatchesB1AndSpringLimitApplies) {
  MaterialTable mats = two_materials(0.65, 0.5, 0.01);
  ContactModel model;
  const TimeStepInfo hm = compute_time_step(mats, {0}, {1}, 0.0015 * 0.95, model);
  EXPECT_NEAR(hm.rayleigh_s, 6.5465e-6, 1e-9);
  EXPECT_NEAR(hm.chosen_s, 1.309304e-6, 1e-11);
  EXPECT_EQ(hm.limited_by, "rayleigh");
  // a very strong yield stress makes the hysteretic spring the limit
  MaterialTable hard = two_materials(0.65, 0.5, 0.01, 5e9);
  model.normal = NormalLaw::hysteretic;
  const TimeStepInfo hy = compute_time_step(hard, {0}, {1}, 0.0015, model);
  const double m = 1150.0 * 4.0 / 3.0 * std::numbers::pi * std::pow(0.0015, 3);
  const double k2 = 5.0 * 0.00075 * 5e9 / (0.65 * 0.65);
  EXPECT_NEAR(hy.spring_limit_s, 0.2 * std::numbers::pi * std::sqrt(0.5 * m / k2), 1e-15);
  EXPECT_EQ(hy.limited_by, "spring");
  EXPECT_DOUBLE_EQ(hy.chosen_s, hy.spring_limit_s);
}
