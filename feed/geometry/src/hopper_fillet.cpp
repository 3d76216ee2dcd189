// SPDX-License-Identifier: MIT
// The rounded edge of the hopper window (HopperWindow::edge_radius_m > 0): the fillet between the bore and
// the window's walls, its distance and normal. The model (the barrel opened by a ball of radius r, the
// centre curve K of the fillet) is in the header, the equations in
// docs/screw-geometry.md#rounded-hopper-edge.
#include "granutherm/feed/screw_geometry.hpp"

#include "screw_geometry_detail.hpp"

namespace gt::feed {

using namespace geometry_detail;

namespace {

// The corner curve K_c(phi) = (a + r cos phi, sqrt(R^2 - (a + r cos phi)^2), r sin phi), phi in [0, pi/2],
// in a frame with x >= 0 and u the axial distance beyond the window's end; f = |Q - K_c|^2 and the first
// two derivatives of f/2.
struct CornerCurve {
  double a, r, R;
  struct Eval {
    double f, g, h;
  };
  Eigen::Vector3d at(double phi) const {
    const double x = a + r * std::cos(phi);
    return {x, std::sqrt(R * R - x * x), r * std::sin(phi)};
  }
  Eval eval(const Eigen::Vector3d& q, double phi) const {
    const double c = std::cos(phi), s = std::sin(phi);
    const double xk = a + r * c, yk = std::sqrt(R * R - xk * xk), uk = r * s;
    const double x1 = -r * s, y1 = -xk * x1 / yk, u1 = r * c;
    const double x2 = -r * c, y2 = -(x1 * x1 + xk * x2 + y1 * y1) / yk, u2 = -r * s;
    const double dx = q.x() - xk, dy = q.y() - yk, du = q.z() - uk;
    return {dx * dx + dy * dy + du * du, -(dx * x1 + dy * y1 + du * u1),
            x1 * x1 + y1 * y1 + u1 * u1 - (dx * x2 + dy * y2 + du * u2)};
  }
  // Nearest point's parameter: the best of 17 samples, then Newton on f' = 0 kept inside the bracket of the
  // neighbouring samples (bisection where Newton would leave it or f'' <= 0), to machine precision.
  double foot(const Eigen::Vector3d& q) const {
    constexpr int kN = 16;
    const double step = 0.5 * kPi / kN;
    int best = 0;
    double best_f = eval(q, 0.0).f;
    for (int i = 1; i <= kN; ++i) {
      const double f = eval(q, i * step).f;
      if (f < best_f) best_f = f, best = i;
    }
    double lo = std::max(best - 1, 0) * step, hi = std::min(best + 1, kN) * step;
    if (eval(q, lo).g >= 0.0) return best == 0 ? 0.0 : best * step;
    if (eval(q, hi).g <= 0.0) return best == kN ? 0.5 * kPi : best * step;
    double phi = best * step;
    for (int it = 0; it < 100; ++it) {
      const Eval e = eval(q, phi);
      (e.g < 0.0 ? lo : hi) = phi;
      double next = e.h > 0.0 ? phi - e.g / e.h : 0.5 * (lo + hi);
      if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
      const bool done = std::abs(next - phi) <= 1e-15 || hi - lo <= 1e-15;
      phi = next;
      if (done) break;
    }
    return phi;
  }
};

}  // namespace

void ScrewBarrelGeometry::init_fillet() {
  const double r = w_.edge_radius_m, R = r_bore_ + r;
  fillet_a_ = r_bore_ * std::sin(w_.half_angle_rad);
  fillet_cy_ = std::sqrt(std::max(R * R - (fillet_a_ + r) * (fillet_a_ + r), 0.0));
  fillet_upstream_ = r > 0.0 && w_.z_begin_m > s_.z_start_m;
  fillet_z_lo_ = w_.z_begin_m - (fillet_upstream_ ? r : 0.0);
  fillet_z_hi_ = w_.z_end_m + r;
}

// The bore is cut away where its ball centre R e_rho lies within r of the hopper prism (|x| <= a, y >= 0,
// z_begin <= z <= z_end); there the fillet answers.
bool ScrewBarrelGeometry::in_fillet_zone(double z, double ct, double st) const {
  if (!(st > 0.0)) return false;
  const double r = w_.edge_radius_m, R = r_bore_ + r;
  const double dx = std::max(R * std::abs(ct) - fillet_a_, 0.0);
  double du = std::max(z - w_.z_end_m, 0.0);
  if (fillet_upstream_)
    du = std::max(du, w_.z_begin_m - z);
  else if (z < w_.z_begin_m)
    return false;
  return dx * dx + du * du < r * r;
}

void ScrewBarrelGeometry::hopper_fillet(const Eigen::Vector3d& p, double radius, double skin,
                                        WallContacts& out) const {
  const double r = w_.edge_radius_m, R = r_bore_ + r, a = fillet_a_;
  const double sx = p.x() < 0.0 ? -1.0 : 1.0;
  const Eigen::Vector3d q(std::abs(p.x()), p.y(), p.z());  // mirrored to x >= 0
  // K_a: the axial centre line (a + r, C_y, z), z_begin <= z <= z_end.
  Eigen::Vector3d best(a + r, fillet_cy_, std::clamp(q.z(), w_.z_begin_m, w_.z_end_m));
  double best_d2 = (q - best).squaredNorm();
  auto consider = [&](const Eigen::Vector3d& k) {
    const double d2 = (q - k).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best = k;
  };
  const double rho_q = std::hypot(q.x(), q.y());
  const CornerCurve corner{a, r, R};
  for (int e = 0; e < (fillet_upstream_ ? 2 : 1); ++e) {
    const double ze = e == 0 ? w_.z_end_m : w_.z_begin_m, su = e == 0 ? 1.0 : -1.0;  // z = ze + su u
    // K_b: the arc rho = R, u = r over |x| <= a: the point at q's azimuth (its ends are the corner curves').
    if (rho_q > 0.0 && q.y() > 0.0 && R * q.x() / rho_q <= a)
      consider(Eigen::Vector3d(R * q.x() / rho_q, R * q.y() / rho_q, ze + su * r));
    // K_c: the corner curve, unless its bounding box (a <= x <= a + r, C_y <= y <= sqrt(R^2 - a^2),
    // 0 <= u <= r) is already farther than the best point.
    const Eigen::Vector3d ql(q.x(), q.y(), su * (q.z() - ze));
    const double bx = std::max({a - ql.x(), ql.x() - a - r, 0.0});
    const double by = std::max({fillet_cy_ - ql.y(), ql.y() - std::sqrt(R * R - a * a), 0.0});
    const double bu = std::max({-ql.z(), ql.z() - r, 0.0});
    if (bx * bx + by * by + bu * bu >= best_d2) continue;
    const Eigen::Vector3d k = corner.at(corner.foot(ql));
    consider(Eigen::Vector3d(k.x(), k.y(), ze + su * k.z()));
  }
  const double d = std::sqrt(best_d2);
  if (d - r - radius >= skin || d <= 0.0) return;
  const Eigen::Vector3d n = (q - best) / d;
  const Eigen::Vector3d x = best + r * n;
  push(out, Eigen::Vector3d(sx * x.x(), x.y(), x.z()), Eigen::Vector3d(sx * n.x(), n.y(), n.z()),
       Eigen::Vector3d::Zero(), d - r, radius, SurfaceId::hopper_edge);
}

}  // namespace gt::feed
