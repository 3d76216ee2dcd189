// SPDX-License-Identifier: MIT
// Analytic screw and barrel distance functions: the barrel's bore, its grooves, the hopper window's rim
// and the outlet flange (the screw is screw_geometry.cpp); the physics and the algorithm are in the header.
#include "granutherm/feed/screw_geometry.hpp"

#include "screw_geometry_detail.hpp"

namespace gt::feed {

using namespace geometry_detail;

bool ScrewBarrelGeometry::in_window(double theta, double z) const {
  return w_.enabled && z >= w_.z_begin_m && z <= w_.z_end_m &&
         std::abs(wrap_pi(theta - 0.5 * kPi)) <= w_.half_angle_rad;
}

void ScrewBarrelGeometry::query_barrel(const Eigen::Vector3d& p, double radius, WallContacts& out,
                                       double skin) const {
  const double reach = radius + skin;
  const double rho = std::hypot(p.x(), p.y());
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  // End plate z = z_start over the annulus R_s .. R_b (+ groove depth if grooves reach the plate).
  const double d_plate = p.z() - s_.z_start_m;
  if (d_plate - radius < skin) {
    const bool grooved_at_plate = g_.kind != GrooveKind::none && g_.z_begin_m <= s_.z_start_m;
    const double r_out = r_bore_ + (grooved_at_plate ? g_.depth_m : 0.0);
    if (rho >= r_root_ && rho <= r_out) {
      push(out, Eigen::Vector3d(p.x(), p.y(), s_.z_start_m), Eigen::Vector3d(0, 0, 1), zero, d_plate, radius,
           SurfaceId::end_plate);
    }
  }
  if (rho + reach < r_bore_ || p.z() + reach < s_.z_start_m) return;
  // the point's angle only where the hopper window or the grooves ask for it (atan2 is not cheap)
  const bool rounded = w_.edge_radius_m > 0.0;  // rounded edge: hopper_fillet.cpp, no angle needed
  const bool window_z = w_.enabled && !rounded && p.z() >= w_.z_begin_m && p.z() <= w_.z_end_m;
  const bool grooved = g_.kind != GrooveKind::none;
  const double theta = window_z || grooved ? std::atan2(p.y(), p.x()) : 0.0;
  const double ct = rho > 0.0 ? p.x() / rho : 1.0, st = rho > 0.0 ? p.y() / rho : 0.0;
  if (window_z && in_window(theta, p.z())) {
    hopper_rim(p, rho, radius, skin, out);
    return;
  }
  if (rounded && w_.enabled && p.z() >= fillet_z_lo_ && p.z() <= fillet_z_hi_ &&
      in_fillet_zone(p.z(), ct, st)) {
    hopper_fillet(p, radius, skin, out);
    return;
  }
  if (f_.enabled && p.z() > f_.z_m) {  // beyond the bore's end: the flange's face or its lip
    if (rho >= r_bore_) {
      const double d = p.z() - f_.z_m;
      if (d - radius < skin)
        push(out, Eigen::Vector3d(p.x(), p.y(), f_.z_m), Eigen::Vector3d(0, 0, 1), zero, d, radius,
             SurfaceId::barrel_flange);
    } else {
      const Eigen::Vector3d x(r_bore_ * ct, r_bore_ * st, f_.z_m);
      const double d = (p - x).norm();
      if (d - radius < skin && d > 0.0) push(out, x, (p - x) / d, zero, d, radius, SurfaceId::barrel_flange);
    }
    return;
  }
  bool bore_in_groove = false;
  if (grooved) grooves(p, rho, theta, radius, skin, out, bore_in_groove);
  const double d_bore = r_bore_ - rho;
  if (!bore_in_groove && d_bore - radius < skin && p.z() >= s_.z_start_m) {
    push(out, Eigen::Vector3d(r_bore_ * ct, r_bore_ * st, p.z()), Eigen::Vector3d(-ct, -st, 0.0), zero,
         d_bore, radius, SurfaceId::barrel);
  }
}

void ScrewBarrelGeometry::hopper_rim(const Eigen::Vector3d& p, double rho, double radius, double skin,
                                     WallContacts& out) const {
  // Nearest point of the window's rim (two axial lines, two arcs on the bore); the point is inside.
  const double theta = std::atan2(p.y(), p.x());
  const double t_lo = 0.5 * kPi - w_.half_angle_rad, t_hi = 0.5 * kPi + w_.half_angle_rad;
  Eigen::Vector3d best(0, 0, 0);
  double best_d2 = 1e300;
  for (double tl : {t_lo, t_hi}) {
    const Eigen::Vector3d x(r_bore_ * std::cos(tl), r_bore_ * std::sin(tl), p.z());
    const double d2 = (p - x).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best = x;
  }
  const double ct = rho > 0.0 ? p.x() / rho : std::cos(theta), st = rho > 0.0 ? p.y() / rho : std::sin(theta);
  for (double ze : {w_.z_begin_m, w_.z_end_m}) {
    const Eigen::Vector3d x(r_bore_ * ct, r_bore_ * st, ze);
    const double d2 = (p - x).squaredNorm();
    if (d2 < best_d2) best_d2 = d2, best = x;
  }
  const double d = std::sqrt(best_d2);
  if (d - radius >= skin || d <= 0.0) return;
  push(out, best, (p - best) / d, Eigen::Vector3d::Zero(), d, radius, SurfaceId::hopper_edge);
}

void ScrewBarrelGeometry::grooves(const Eigen::Vector3d& p, double rho, double theta, double radius,
                                  double skin, WallContacts& out, bool& bore_in_groove) const {
  const double reach = radius + skin;
  const double z0 = g_.z_begin_m, z1 = g_.z_end_m;
  if (p.z() + reach < z0 || p.z() - reach > z1) return;
  const double pitch = kTwoPi / g_.count;
  const bool helical = g_.kind == GrooveKind::helical;
  // Angle of the point relative to the centre of the nearest groove at axial position z.
  auto rel = [&](double z) {
    const double a0 = theta - g_.phase_rad - (helical ? (z - z0) / c_g_ : 0.0);
    return a0 - pitch * std::nearbyint(a0 / pitch);
  };
  const double delta = rel(p.z());
  const bool z_in = p.z() >= z0 && p.z() <= z1;
  bore_in_groove = z_in && std::abs(delta) < beta_;
  const double ct = rho > 0.0 ? p.x() / rho : 1.0, st = rho > 0.0 ? p.y() / rho : 0.0;
  const Eigen::Vector3d zero = Eigen::Vector3d::Zero();
  const double r_floor = r_bore_ + g_.depth_m;
  // Floor.
  if (bore_in_groove && r_floor - rho - radius < skin) {
    push(out, Eigen::Vector3d(r_floor * ct, r_floor * st, p.z()), Eigen::Vector3d(-ct, -st, 0.0), zero,
         r_floor - rho, radius, SurfaceId::barrel_groove_floor);
  }
  // Side walls (ruled by radial lines) and their lips at the bore, on both sides of the groove.
  for (double side : {1.0, -1.0}) {
    const double dw = delta - side * beta_;  // angle of the point from the wall (fluid side: -side * dw > 0)
    double psi, fr, zf;                      // foot: relative angle, radius, z
    Eigen::Vector3d n;
    if (!helical) {
      psi = -dw;
      fr = rho * std::cos(dw);
      zf = p.z();
      const double tw = theta + psi;
      n = side * Eigen::Vector3d(std::sin(tw), -std::cos(tw), 0.0);
    } else {
      // Helical sweep of lead c_g: the wall is the profile line zeta = 0; the point's axial offset from it at
      // its own angle is zeta = -c_g dw. Inside the groove (-side dw > 0) means zeta side c_g > 0.
      const double zeta = -c_g_ * dw;
      const double fluid = side * c_g_ > 0.0 ? 1.0 : -1.0;
      const Piece wall = make_line(0.0, 0.0, 1.0, 0.0, 1e300, 0.0, fluid, SurfaceId::barrel_groove_wall);
      const SweepFoot f = sweep_piece(wall, rho, zeta, c_g_);
      psi = f.psi;
      fr = f.fr;
      zf = p.z() - zeta + c_g_ * psi;
      const Eigen::Vector3d nl = sweep_normal(f.gr, f.gz, f.fr, f.sp, f.cp, c_g_);
      n = Eigen::Vector3d(nl.x() * ct - nl.y() * st, nl.x() * st + nl.y() * ct, nl.z());
    }
    const double tf = theta + psi;
    const Eigen::Vector3d xw(fr * std::cos(tf), fr * std::sin(tf), zf);
    const bool wall_in = fr >= r_bore_ && fr <= r_floor && zf >= z0 && zf <= z1 && std::abs(dw) < 0.5 * kPi;
    if (wall_in) {
      const double dist = (p - xw).dot(n);
      if (dist - radius < skin) push(out, xw, n, zero, dist, radius, SurfaceId::barrel_groove_wall);
    } else if (bore_in_groove && fr < r_bore_ && rho + reach >= r_bore_) {
      // Lip: straight line (axial) or helix (helical) at the bore; foot by the same sweep with a point
      // profile.
      Eigen::Vector3d xl;
      if (!helical) {
        const double tw = theta - dw;
        xl = Eigen::Vector3d(r_bore_ * std::cos(tw), r_bore_ * std::sin(tw), p.z());
      } else {
        const Piece lip = make_arc(r_bore_, 0.0, 0.0, true, 1.0, 1.0, SurfaceId::barrel_groove_lip);
        const double zeta = -c_g_ * dw;
        const SweepFoot f = sweep_piece(lip, rho, zeta, c_g_);
        const double tl = theta + f.psi;
        xl = Eigen::Vector3d(r_bore_ * std::cos(tl), r_bore_ * std::sin(tl), p.z() - zeta + c_g_ * f.psi);
      }
      const double d = (p - xl).norm();
      if (d - radius < skin && d > 0.0 && xl.z() >= z0 && xl.z() <= z1) {
        push(out, xl, (p - xl) / d, zero, d, radius, SurfaceId::barrel_groove_lip);
      }
    }
  }
  // End walls z = z_begin (fluid +z) and z = z_end (fluid -z), and their lips at the bore.
  for (int e = 0; e < 2; ++e) {
    const double ze = e == 0 ? z0 : z1;
    const double sgn = e == 0 ? 1.0 : -1.0;
    const double dist = sgn * (p.z() - ze);
    if (dist - radius >= skin || std::abs(rel(ze)) >= beta_) continue;
    if (rho >= r_bore_ && rho <= r_floor) {
      push(out, Eigen::Vector3d(p.x(), p.y(), ze), Eigen::Vector3d(0, 0, sgn), zero, dist, radius,
           SurfaceId::barrel_groove_end);
    } else if (rho < r_bore_ && bore_in_groove) {
      const Eigen::Vector3d xl(r_bore_ * ct, r_bore_ * st, ze);
      const double d = (p - xl).norm();
      if (d - radius < skin && d > 0.0)
        push(out, xl, (p - xl) / d, zero, d, radius, SurfaceId::barrel_groove_lip);
    }
  }
}

}  // namespace gt::feed
