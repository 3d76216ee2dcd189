// SPDX-License-Identifier: MIT
// The rounded hopper edge (HopperWindow::edge_radius_m, docs/screw-geometry.md#rounded-hopper-edge) against
// exact geometry: the axial-edge cylinder, the torus sections, the corner blend; continuity of gap and normal
// across the joins (bore <-> fillet, fillet <-> the window's walls); the sharp rim as r = 0 and as the limit;
// a sphere rolled across the edge; the constructor's refusals.
#include <gtest/gtest.h>

#include "support/screw_test_stand.hpp"

#include <Eigen/Geometry>

#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>

#include "granutherm/feed/screw_geometry.hpp"

using namespace gt::feed;
using Eigen::Vector3d;

namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kRb = 0.0151;  // bore of the test-stand screw
constexpr double kAlpha = 0.6, kR = 0.001, kZb = 0.01, kZe = 0.07;

HopperWindow window(double r, double z_begin = kZb) {
  return {
      .enabled = true, .z_begin_m = z_begin, .z_end_m = kZe, .half_angle_rad = kAlpha, .edge_radius_m = r};
}

// The exact fillet, independently of the code: a = R_b sin(alpha), axial centre line (a + r, C_y).
struct Exact {
  double r = kR, R = kRb + kR, a = kRb * std::sin(kAlpha);
  double cx() const { return a + r; }
  double cy() const { return std::sqrt(R * R - cx() * cx()); }
};

// The one barrel contact of a query (the fillet and the bore never answer together).
// skin 4 mm: reach 6 mm, short of the end plate (z = 0) for z > 8 mm
WallContact only(const ScrewBarrelGeometry& g, const Vector3d& p, double radius = 0.002,
                 double skin = 0.004) {
  WallContacts out;
  g.query_barrel(p, radius, out, skin);
  EXPECT_EQ(out.size, 1) << p.transpose();
  return out.items[0];
}

}  // namespace

TEST(HopperFillet, AxialEdgeIsACylinderOfRadiusR) {
  const ScrewBarrelGeometry g(gt::test::screw_test_stand(), {}, window(kR));
  const Exact e;
  const Vector3d c(e.cx(), e.cy(), 0.04);
  const Vector3d n_bore = -Vector3d(e.cx(), e.cy(), 0.0) / e.R, n_side(-1.0, 0.0, 0.0);
  for (double w : {0.1, 0.25, 0.5, 0.75, 1.0}) {  // directions across the fillet's wedge
    const Vector3d n = ((1.0 - w) * n_bore + w * n_side).normalized();
    for (double t : {0.0015, 0.002, 0.0032}) {
      for (double sx : {1.0, -1.0}) {
        const Vector3d p(sx * (c.x() + t * n.x()), c.y() + t * n.y(), c.z());
        const WallContact k = only(g, p);
        EXPECT_EQ(k.surface, SurfaceId::hopper_edge);
        EXPECT_NEAR(k.distance, t - kR, 1e-15);
        EXPECT_NEAR(k.gap, t - kR - 0.002, 1e-15);
        EXPECT_NEAR((k.normal - Vector3d(sx * n.x(), n.y(), 0.0)).norm(), 0.0, 1e-13);
        EXPECT_NEAR((k.point - Vector3d(sx * (c.x() + kR * n.x()), c.y() + kR * n.y(), c.z())).norm(), 0.0,
                    1e-15);
        EXPECT_EQ(k.wall_velocity.norm(), 0.0);
      }
    }
  }
  EXPECT_NEAR(g.hopper_side_wall_radius(), std::hypot(e.a, e.cy()), 1e-17);
  EXPECT_NEAR(g.hopper_end_wall_radius(), kRb + kR, 1e-17);
}

TEST(HopperFillet, EndEdgesAreTorusSections) {
  const ScrewBarrelGeometry g(gt::test::screw_test_stand(), {}, window(kR));
  const double R = kRb + kR;
  for (double az : {0.5 * kPi, 0.5 * kPi + 0.3, 0.5 * kPi - 0.45}) {  // azimuths over the window
    const Vector3d er(std::cos(az), std::sin(az), 0.0);
    for (int end = 0; end < 2; ++end) {
      const double su = end == 0 ? 1.0 : -1.0, zc = end == 0 ? kZe + kR : kZb - kR;  // tube centre z
      for (double w : {0.1, 0.3, 0.7, 1.0}) {
        const double dr = -std::cos(0.5 * kPi * w), du = -std::sin(0.5 * kPi * w);  // the quadrant (-, -)
        for (double t : {0.0012, 0.0025}) {
          const Vector3d p = (R + t * dr) * er + Vector3d(0.0, 0.0, zc + su * t * du);
          const WallContact k = only(g, p);
          EXPECT_EQ(k.surface, SurfaceId::hopper_edge);
          EXPECT_NEAR(k.distance, t - kR, 2e-15);
          EXPECT_NEAR((k.normal - (dr * er + Vector3d(0, 0, su * du))).norm(), 0.0, 1e-12);
        }
      }
    }
  }
}

TEST(HopperFillet, CornerBlendIsThePipeAboutTheCornerCurve) {
  const ScrewBarrelGeometry g(gt::test::screw_test_stand(), {}, window(kR));
  const Exact e;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int corner_feet = 0;
  for (int i = 0; i < 600; ++i) {
    // near the downstream corner at +x: (a, R_b cos alpha, z_end)
    const Vector3d p(e.a + 0.0015 * U(rng), kRb * std::cos(kAlpha) - 0.002 + 0.0015 * U(rng),
                     kZe + 0.0015 * U(rng));
    WallContacts out;
    g.query_barrel(p, 0.002, out, 0.004);
    ASSERT_EQ(out.size, 1);
    const WallContact& k = out.items[0];
    if (k.surface != SurfaceId::hopper_edge) continue;
    const Vector3d kc = k.point - kR * k.normal;  // the centre-curve point
    EXPECT_NEAR(std::hypot(kc.x(), kc.y()), e.R, 1e-15);
    EXPECT_NEAR((p - kc).norm() - kR, k.distance, 1e-15);
    // brute force over the whole centre curve K near the corner (line, corner curve, arc)
    double best = 1e300;
    for (int j = 0; j <= 20000; ++j) {
      const double phi = 0.5 * kPi * j / 20000.0, x = e.a + kR * std::cos(phi);
      best = std::min(best, (p - Vector3d(x, std::sqrt(e.R * e.R - x * x), kZe + kR * std::sin(phi))).norm());
      const Vector3d line(e.cx(), e.cy(), kZe - 0.004 * j / 20000.0);
      best = std::min(best, (p - line).norm());
      const double ang = 0.5 * kPi - std::asin(e.a / e.R) * j / 20000.0;
      best = std::min(best, (p - Vector3d(e.R * std::cos(ang), e.R * std::sin(ang), kZe + kR)).norm());
    }
    EXPECT_LE(k.distance + kR, best + 1e-15);
    EXPECT_GE(k.distance + kR, best - 2e-9);  // the samples' spacing
    if (kc.x() < e.cx() - 1e-9 && kc.z() > kZe + 1e-9 && kc.x() > e.a + 1e-9) {
      ++corner_feet;
      // a foot on the corner curve: P - K* normal to the curve's tangent there (the exact foot condition)
      const double c = (kc.x() - e.a) / kR, s = (kc.z() - kZe) / kR;
      const Vector3d tan(-kR * s, kR * s * kc.x() / kc.y(), kR * c);
      EXPECT_NEAR((p - kc).dot(tan.normalized()), 0.0, 1e-15);
    }
  }
  EXPECT_GT(corner_feet, 10);
}

TEST(HopperFillet, GapAndNormalAreContinuousAcrossTheJoins) {
  const ScrewBarrelGeometry g(gt::test::screw_test_stand(), {}, window(kR));
  const Exact e;
  // Bore <-> fillet: the radial plane through the fillet's axial centre line, from both sides.
  const double ac = std::atan2(e.cy(), e.cx());  // lab angle of the bore's tangent line
  for (double eps : {1e-7, 1e-9}) {
    const double rho = kRb - 0.0015;
    const WallContact in = only(g, Vector3d(rho * std::cos(ac + eps), rho * std::sin(ac + eps), 0.04));
    const WallContact out = only(g, Vector3d(rho * std::cos(ac - eps), rho * std::sin(ac - eps), 0.04));
    EXPECT_EQ(in.surface, SurfaceId::hopper_edge);
    EXPECT_EQ(out.surface, SurfaceId::barrel);
    EXPECT_NEAR(in.distance, out.distance, 2.0 * eps * rho);
    EXPECT_NEAR((in.normal - out.normal).norm(), 0.0, 10.0 * eps);  // G1: the curvature jumps
  }
  // The same downstream of the window (z = z_end + r), straight up.
  for (double eps : {1e-7, 1e-9}) {
    const WallContact in = only(g, Vector3d(0.0, kRb - 0.0015, kZe + kR - eps));
    const WallContact out = only(g, Vector3d(0.0, kRb - 0.0015, kZe + kR + eps));
    EXPECT_EQ(in.surface, SurfaceId::hopper_edge);
    EXPECT_EQ(out.surface, SurfaceId::barrel);
    EXPECT_NEAR(in.distance, out.distance, 2.0 * eps);
    EXPECT_NEAR((in.normal - out.normal).norm(), 0.0, 4.0 * eps / 0.0015);
  }
  // Fillet <-> side plane x = a: on the fillet's tangent line's normal, the side plane's distance and normal.
  for (double t : {0.0005, 0.002}) {
    const WallContact k = only(g, Vector3d(e.a - t, e.cy(), 0.04));
    EXPECT_NEAR(k.distance, t, 1e-15);
    EXPECT_NEAR((k.normal - Vector3d(-1, 0, 0)).norm(), 0.0, 1e-15);
    EXPECT_NEAR(std::hypot(k.point.x(), k.point.y()), g.hopper_side_wall_radius(), 1e-15);
  }
  // Fillet <-> end plane z = z_end: distance and normal of the plane.
  for (double t : {0.0005, 0.002}) {
    const WallContact k = only(g, Vector3d(0.0, kRb + kR, kZe - t));
    EXPECT_NEAR(k.distance, t, 1e-15);
    EXPECT_NEAR((k.normal - Vector3d(0, 0, -1)).norm(), 0.0, 1e-15);
  }
  // Everywhere near the edges: the barrel's distance is 1-Lipschitz (what the gap bounds of the surface
  // groups rely on) and its normal is the gradient of the distance.
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  for (int i = 0; i < 2000; ++i) {
    const double az = 0.5 * kPi - kAlpha + 0.08 * U(rng), rho = kRb - 0.001 + 0.0015 * U(rng);
    const Vector3d p(rho * std::cos(az), rho * std::sin(az), (i % 2 ? kZe : kZb) + 0.002 * U(rng));
    const Vector3d q = p + 1e-5 * Vector3d(U(rng), U(rng), U(rng));
    const WallContact a = only(g, p), b = only(g, q);
    EXPECT_LE(std::abs(a.distance - b.distance), (p - q).norm() * (1.0 + 1e-9)) << p.transpose();
    const double h = 1e-8;
    Vector3d grad;
    for (int d = 0; d < 3; ++d) {
      Vector3d hp = p, hm = p;
      hp[d] += h, hm[d] -= h;
      grad[d] = (only(g, hp).distance - only(g, hm).distance) / (2.0 * h);
    }
    EXPECT_NEAR((grad - a.normal).norm(), 0.0, 1e-5) << p.transpose();
  }
}

TEST(HopperFillet, SphereRolledAcrossTheEdgeSeesASmoothNormal) {
  const ScrewBarrelGeometry g(gt::test::screw_test_stand(), {}, window(kR));
  const Exact e;
  const double rs = 0.002, off = kR + rs;  // the centre rolls at the sphere radius from the surface
  // Cross-section at z = 0.04: along the bore toward the window, around the axial fillet, up the side wall.
  const double ac = std::atan2(e.cy(), e.cx());
  std::vector<Vector3d> path;
  for (int i = 0; i <= 50; ++i) {  // bore: the centre at rho = R_b - rs, lab angle from ac - 0.1 to ac
    const double t = ac - 0.1 + 0.1 * i / 50.0;
    path.emplace_back((kRb - rs) * std::cos(t), (kRb - rs) * std::sin(t), 0.04);
  }
  const Vector3d n0 = -Vector3d(e.cx(), e.cy(), 0) / e.R, n1(-1, 0, 0);
  const double span = std::acos(n0.dot(n1));
  for (int i = 1; i <= 200; ++i) {  // around the fillet: the direction turns from the bore's to the side's
    const double s = span * i / 200.0;
    const Vector3d n = std::cos(s) * n0 + std::sin(s) * (n1 - n0.dot(n1) * n0).normalized();
    path.push_back(Vector3d(e.cx(), e.cy(), 0.04) + off * n);
  }
  double max_turn = 0.0;
  Vector3d last(0, 0, 0);
  for (size_t i = 0; i < path.size(); ++i) {
    const WallContact k = only(g, path[i], rs, 0.001);
    EXPECT_NEAR(k.gap, 0.0, 2e-15) << i;  // touching all along, no jump in the overlap
    if (i > 0) max_turn = std::max(max_turn, std::acos(std::clamp(k.normal.dot(last), -1.0, 1.0)));
    last = k.normal;
  }
  EXPECT_LT(max_turn, 1.01 * std::max(span / 200.0, 0.1 / 50.0));  // no kink: the steps' own turning
  EXPECT_NEAR((last - n1).norm(), 0.0, 1e-15);
}

TEST(HopperFillet, ZeroRadiusIsTheSharpRimAndItsLimit) {
  const ScrewBarrelGeometry sharp(gt::test::screw_test_stand(), {}, window(0.0));
  const ScrewBarrelGeometry tiny(gt::test::screw_test_stand(), {}, window(1e-10));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> U(-1.0, 1.0);
  int rims = 0;
  for (int i = 0; i < 3000; ++i) {
    const double az = 0.5 * kPi + (kAlpha + 0.05) * U(rng), rho = kRb - 0.0015 + 0.001 * U(rng);
    const Vector3d p(rho * std::cos(az), rho * std::sin(az), kZb + (kZe - kZb) * (0.5 + 0.6 * U(rng)));
    WallContacts s, t;
    sharp.query_barrel(p, 0.002, s, 0.0005);
    tiny.query_barrel(p, 0.002, t, 0.0005);
    ASSERT_EQ(s.size, t.size) << p.transpose();
    for (int k = 0; k < s.size; ++k) {
      const WallContact &x = s.items[k], &y = t.items[k];
      EXPECT_EQ(x.surface, y.surface);
      EXPECT_NEAR(x.distance, y.distance, 1e-9);
      EXPECT_NEAR((x.normal - y.normal).norm(), 0.0, 1e-6);
      if (x.surface != SurfaceId::hopper_edge) continue;
      ++rims;
      // r = 0: the nearest of the rim's lines (x = +-a, y = R_b cos alpha) and arcs (rho = R_b, z_begin,
      // z_end)
      const Vector3d er(p.x() / std::hypot(p.x(), p.y()), p.y() / std::hypot(p.x(), p.y()), 0.0);
      const double lo = 0.5 * kPi - kAlpha, hi = 0.5 * kPi + kAlpha;  // as the sharp rim evaluates them
      const double rb = sharp.bore_radius();  // D/2 + clearance, not the literal 0.0151
      double d = std::min((p - Vector3d(rb * std::cos(lo), rb * std::sin(lo), p.z())).norm(),
                          (p - Vector3d(rb * std::cos(hi), rb * std::sin(hi), p.z())).norm());
      d = std::min(
          {d, (p - (rb * er + Vector3d(0, 0, kZb))).norm(), (p - (rb * er + Vector3d(0, 0, kZe))).norm()});
      EXPECT_DOUBLE_EQ(x.distance, d);
    }
  }
  EXPECT_GT(rims, 100);
}

TEST(HopperFillet, ImpossibleRadiiAreRefused) {
  const ScrewParams s = gt::test::screw_test_stand();
  EXPECT_THROW(ScrewBarrelGeometry(s, {}, window(-1e-3)), std::invalid_argument);
  EXPECT_THROW(ScrewBarrelGeometry(s, {}, window(0.036, 0.0)), std::invalid_argument);  // > half of 70 mm
  EXPECT_NO_THROW(ScrewBarrelGeometry(s, {}, window(0.01)));  // the upstream fillet ends at the end plate
  EXPECT_THROW(ScrewBarrelGeometry(s, {}, window(0.011)), std::invalid_argument);  // would cut the end plate
  HopperWindow wide = window(kR);
  wide.half_angle_rad = 0.5 * kPi;
  EXPECT_THROW(ScrewBarrelGeometry(s, {}, wide), std::invalid_argument);
  wide.edge_radius_m = 0.0;
  EXPECT_NO_THROW(ScrewBarrelGeometry(s, {}, wide));
  const GrooveParams grooves{.kind = GrooveKind::axial,
                             .count = 4,
                             .width_m = 0.004,
                             .depth_m = 0.001,
                             .z_begin_m = 0.0,
                             .z_end_m = 0.1};
  EXPECT_THROW(ScrewBarrelGeometry(s, grooves, window(kR)), std::invalid_argument);
  const ScrewParams short_screw = gt::test::screw_test_stand(5.0, kZe);
  EXPECT_THROW(
      ScrewBarrelGeometry(short_screw, {}, window(kR), OutletFlange{.enabled = true, .z_m = kZe + 0.5 * kR}),
      std::invalid_argument);  // the flange would cut the downstream fillet
  EXPECT_NO_THROW(
      ScrewBarrelGeometry(short_screw, {}, window(kR), OutletFlange{.enabled = true, .z_m = kZe + 1.5 * kR}));
}
