// SPDX-License-Identifier: MIT
// Analytic screw and barrel distance functions: the screw (the barrel is barrel_geometry.cpp); the physics
// and the algorithm are in the header.
#include "granutherm/feed/screw_geometry.hpp"

#include "screw_geometry_detail.hpp"

#include <Eigen/Geometry>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace gt::feed {
using namespace geometry_detail;

const char* to_string(SurfaceId s) {
  switch (s) {
    case SurfaceId::barrel:
      return "barrel";
    case SurfaceId::barrel_groove_floor:
      return "barrel_groove_floor";
    case SurfaceId::barrel_groove_wall:
      return "barrel_groove_wall";
    case SurfaceId::barrel_groove_lip:
      return "barrel_groove_lip";
    case SurfaceId::barrel_groove_end:
      return "barrel_groove_end";
    case SurfaceId::hopper_edge:
      return "hopper_edge";
    case SurfaceId::barrel_flange:
      return "barrel_flange";
    case SurfaceId::end_plate:
      return "end_plate";
    case SurfaceId::screw_root:
      return "screw_root";
    case SurfaceId::screw_flight_flank_push:
      return "screw_flight_flank_push";
    case SurfaceId::screw_flight_flank_trail:
      return "screw_flight_flank_trail";
    case SurfaceId::screw_flight_tip:
      return "screw_flight_tip";
    case SurfaceId::screw_flight_tip_edge_push:
      return "screw_flight_tip_edge_push";
    case SurfaceId::screw_flight_tip_edge_trail:
      return "screw_flight_tip_edge_trail";
    case SurfaceId::screw_flight_root_fillet_push:
      return "screw_flight_root_fillet_push";
    case SurfaceId::screw_flight_root_fillet_trail:
      return "screw_flight_root_fillet_trail";
    case SurfaceId::screw_flight_end:
      return "screw_flight_end";
    case SurfaceId::screw_flight_end_edge:
      return "screw_flight_end_edge";
    case SurfaceId::count:
      break;
  }
  return "?";
}

namespace {
// cos and sin of the screw's angle: every granule's query of a step asks for the same phi, so each thread
// keeps the last one (the same values as computing them anew; a query needs up to 7 rotations)
struct Turn {
  double c, s;
  Eigen::Vector3d to_screw(const Eigen::Vector3d& p) const {
    return {c * p.x() + s * p.y(), -s * p.x() + c * p.y(), p.z()};
  }
  Eigen::Vector3d to_lab(const Eigen::Vector3d& p) const {
    return {c * p.x() - s * p.y(), s * p.x() + c * p.y(), p.z()};
  }
};

Turn turn(double phi) {
  thread_local double last = std::numeric_limits<double>::quiet_NaN();
  thread_local Turn t{1.0, 0.0};
  if (!(phi == last)) t = {std::cos(phi), std::sin(phi)}, last = phi;
  return t;
}
}  // namespace

Eigen::Vector3d lab_to_screw(const Eigen::Vector3d& p, double phi) {
  return turn(phi).to_screw(p);
}

Eigen::Vector3d screw_to_lab(const Eigen::Vector3d& p, double phi) {
  return turn(phi).to_lab(p);
}

ScrewBarrelGeometry::ScrewBarrelGeometry(const ScrewParams& s, const GrooveParams& g, const HopperWindow& w,
                                         const OutletFlange& f)
    : s_(s), g_(g), w_(w), f_(f) {
  require(s.diameter_m > 0.0, "diameter must be > 0");
  require(s.channel_depth_m > 0.0 && s.channel_depth_m < 0.5 * s.diameter_m, "need 0 < channel depth < D/2");
  require(s.lead_m > 0.0, "lead must be > 0");
  require(s.flight_width_m > 0.0, "flight width must be > 0");
  require(s.clearance_m >= 0.0, "clearance must be >= 0");
  require(s.tip_edge_radius_m >= 0.0 && s.root_fillet_radius_m >= 0.0, "edge radii must be >= 0");
  require(s.tip_edge_radius_m + s.root_fillet_radius_m <= s.channel_depth_m,
          "tip edge radius + root fillet radius must not exceed the channel depth");
  require(s.z_end_m > s.z_start_m, "z_end must be > z_start");
  require(s.speed_rev_s >= 0.0, "screw speed must be >= 0");
  r_tip_ = 0.5 * s.diameter_m;
  r_root_ = r_tip_ - s.channel_depth_m;
  r_bore_ = r_tip_ + s.clearance_m;
  c_ = (s.right_handed ? 1.0 : -1.0) * s.lead_m / kTwoPi;
  const double cos_tip = r_tip_ / std::sqrt(r_tip_ * r_tip_ + c_ * c_);
  half_b_ = 0.5 * s.flight_width_m / cos_tip;
  require(s.tip_edge_radius_m <= half_b_, "tip edge radius must not exceed half the flight's axial width");
  require(2.0 * (half_b_ + s.root_fillet_radius_m) < s.lead_m, "flight and fillets leave no channel");
  // The + face (toward +z) pushes when omega c < 0 (n . v = -c omega rho^2 / |n| at psi = 0): choose omega
  // so.
  omega_ = -(c_ > 0.0 ? 1.0 : -1.0) * kTwoPi * s.speed_rev_s;
  // Flight profile pieces (flight centred at zeta = 0); the + face (downstream) is the pushing one.
  const double a = half_b_, rt = s.tip_edge_radius_m, rf = s.root_fillet_radius_m;
  const double flank_len = r_tip_ - rt - r_root_ - rf;
  pieces_ = {
      make_line(r_root_ + rf, a, 1.0, 0.0, flank_len, 0.0, 1.0, SurfaceId::screw_flight_flank_push),
      make_line(r_root_ + rf, -a, 1.0, 0.0, flank_len, 0.0, -1.0, SurfaceId::screw_flight_flank_trail),
      make_line(r_tip_, -(a - rt), 0.0, 1.0, 2.0 * (a - rt), 1.0, 0.0, SurfaceId::screw_flight_tip),
      make_arc(r_tip_ - rt, a - rt, rt, true, 1.0, 1.0, SurfaceId::screw_flight_tip_edge_push),
      make_arc(r_tip_ - rt, -(a - rt), rt, true, 1.0, -1.0, SurfaceId::screw_flight_tip_edge_trail),
      make_arc(r_root_ + rf, a + rf, rf, false, -1.0, -1.0, SurfaceId::screw_flight_root_fillet_push),
      make_arc(r_root_ + rf, -(a + rf), rf, false, -1.0, 1.0, SurfaceId::screw_flight_root_fillet_trail),
  };
  z0_ = s.z_start_m - c_ * s.flight_phase_rad;
  if (g.kind != GrooveKind::none) {
    require(g.count >= 1, "groove count must be >= 1");
    require(g.width_m > 0.0 && g.depth_m > 0.0, "groove width and depth must be > 0");
    beta_ = 0.5 * g.width_m / r_bore_;
    require(2.0 * beta_ * g.count < kTwoPi, "grooves overlap (count x width exceeds the bore circumference)");
    require(g.z_end_m > g.z_begin_m, "groove z_end must be > z_begin");
    if (g.kind == GrooveKind::helical) {
      require(g.lead_m != 0.0, "helical grooves need a non-zero lead");
      c_g_ = g.lead_m / kTwoPi;
    }
  }
  if (w.enabled) {
    require(w.z_end_m > w.z_begin_m, "hopper window z_end must be > z_begin");
    require(w.half_angle_rad > 0.0 && w.half_angle_rad < kPi, "hopper half angle must be in (0, pi)");
    require(w.edge_radius_m >= 0.0, "hopper edge radius must be >= 0");
    if (w.edge_radius_m > 0.0) {
      require(
          w.half_angle_rad < 0.5 * kPi,
          "a rounded hopper edge needs an opening angle below 180 deg (at 180 deg the window's side walls "
          "are tangent to the bore: there is no edge)");
      require(g.kind == GrooveKind::none, "a rounded hopper edge in a grooved bore is not modelled");
      require(2.0 * w.edge_radius_m <= w.z_end_m - w.z_begin_m,
              "hopper edge radius must not exceed half the opening's length");
      require(w.z_begin_m <= s.z_start_m || w.z_begin_m - w.edge_radius_m >= s.z_start_m,
              "the hopper edge's upstream fillet would cut the end plate");
    }
    init_fillet();
  }
  if (f.enabled) {
    require(f.z_m >= s.z_end_m, "the outlet flange must lie at or beyond the flight's end");
    require(!w.enabled || f.z_m > w.z_end_m + w.edge_radius_m,
            "the outlet flange must lie beyond the hopper window");
    require(g.kind == GrooveKind::none || f.z_m > g.z_end_m, "the outlet flange must lie beyond the grooves");
  }
}

void ScrewBarrelGeometry::check_sphere_radius(double r_min) const {
  require(r_min > 0.0, "smallest sphere radius must be > 0");
  require(s_.clearance_m < r_min,
          "flight clearance " + std::to_string(s_.clearance_m) +
              " m is not smaller than the smallest sphere radius " + std::to_string(r_min) +
              " m: granules could wedge between flight tip and bore; reduce the clearance");
}

bool ScrewBarrelGeometry::may_touch(const Eigen::Vector3d& p_lab, double radius, double phi,
                                    double skin) const {
  const Eigen::Vector3d p = lab_to_screw(p_lab, phi);  // the barrel tests below are axisymmetric
  const double reach = radius + skin;
  const double rho = std::hypot(p.x(), p.y());
  if (rho + reach >= r_bore_) return true;         // bore, grooves, hopper rim
  if (p.z() - reach <= s_.z_start_m) return true;  // end plate
  if (rho - reach <= r_root_) return true;         // root
  if (rho - reach > r_tip_ || p.z() + reach < s_.z_start_m || p.z() - reach > s_.z_end_m) return false;
  // Flight: exact lower bound of the distance to a flight occupying |zeta| <= a + r_f (see flight_image).
  const double psi_p = std::atan2(p.y(), p.x());
  const double raw = p.z() - z0_ - c_ * psi_p;
  const double zeta = raw - s_.lead_m * std::nearbyint(raw / s_.lead_m);
  const double g = std::abs(zeta) - half_b_ - s_.root_fillet_radius_m;
  if (g <= reach) return true;
  return axial_gap_bound(g, rho, c_, r_root_) <= reach;
}

bool ScrewBarrelGeometry::inside_flight(const Eigen::Vector3d& p_lab, double phi) const {
  const Eigen::Vector3d p = lab_to_screw(p_lab, phi);
  const double rho = std::hypot(p.x(), p.y());
  if (rho <= r_root_ || rho >= r_tip_ || p.z() <= s_.z_start_m || p.z() >= s_.z_end_m) return false;
  const double raw = p.z() - z0_ - c_ * std::atan2(p.y(), p.x());
  return std::abs(raw - s_.lead_m * std::nearbyint(raw / s_.lead_m)) < half_b_;
}

void ScrewBarrelGeometry::query(const Eigen::Vector3d& p_lab, double radius, double phi, WallContacts& out,
                                double skin, QueryParts parts) const {
  if (parts.barrel) query_barrel(p_lab, radius, out, skin);
  const int first = out.size;
  const Turn t = turn(phi);
  if (parts.root || parts.flight) query_screw(t.to_screw(p_lab), radius, out, skin, parts);
  for (int i = first; i < out.size; ++i) {
    WallContact& w = out.items[i];
    w.point = t.to_lab(w.point);
    w.normal = t.to_lab(w.normal);
    w.wall_velocity = t.to_lab(w.wall_velocity);
  }
  // A turning end plate: omega x r (query_barrel left it at rest).
  if (s_.end_plate_turns) {
    for (int i = 0; i < first; ++i) {
      WallContact& w = out.items[i];
      if (w.surface == SurfaceId::end_plate)
        w.wall_velocity = {-omega_ * w.point.y(), omega_ * w.point.x(), 0.0};
    }
  }
}

void ScrewBarrelGeometry::query_screw(const Eigen::Vector3d& p, double radius, WallContacts& out, double skin,
                                      QueryParts parts) const {
  const double reach = radius + skin;
  const double rho_p = std::hypot(p.x(), p.y());
  if (rho_p - reach > r_tip_ || p.z() + reach < s_.z_start_m) return;
  const double psi_p = std::atan2(p.y(), p.x());
  const double cos_p = rho_p > 0.0 ? p.x() / rho_p : 1.0, sin_p = rho_p > 0.0 ? p.y() / rho_p : 0.0;
  // Axial offset from the flight's centre helicoid, reduced to the nearest turn.
  const double raw = p.z() - z0_ - c_ * psi_p;
  const double turns = std::nearbyint(raw / s_.lead_m);
  const double zeta_p = raw - s_.lead_m * turns;
  const double z_base =
      z0_ + c_ * psi_p + s_.lead_m * turns;  // screw-frame z of zeta = 0 at the point's angle
  const double a = half_b_, rf = s_.root_fillet_radius_m;

  // Root cylinder: foot at the point's own angle and z.
  const double d_root = rho_p - r_root_;
  if (parts.root && d_root - radius < skin && p.z() >= s_.z_start_m) {
    const double side = zeta_p >= 0.0 ? 1.0 : -1.0;
    const bool on_floor = std::abs(zeta_p) >= a + rf && std::abs(zeta_p - side * s_.lead_m) >= a + rf;
    if (on_floor || p.z() > s_.z_end_m) {
      const Eigen::Vector3d x(r_root_ * cos_p, r_root_ * sin_p, p.z());
      push(out, x, Eigen::Vector3d(cos_p, sin_p, 0.0), Eigen::Vector3d(-omega_ * x.y(), omega_ * x.x(), 0.0),
           d_root, radius, SurfaceId::screw_root);
    }
  }
  if (!parts.flight) return;
  // This turn's flight and the neighbouring one across the channel.
  const int first_flight = out.size;
  flight_image(rho_p, zeta_p, 0.0, cos_p, sin_p, z_base, radius, skin, out);
  const double other = zeta_p >= 0.0 ? s_.lead_m : -s_.lead_m;
  flight_image(rho_p, zeta_p, other, cos_p, sin_p, z_base, radius, skin, out);
  // Flat end face of the flight in the plane z = z_end: for a centre beyond z_end whose projection lies in
  // the face, and for a centre inside the flight within reach below z_end when the face is its nearest
  // boundary (negative distance: a granule that has sunk in through the face or the knife edge is pushed
  // back out through the face).
  const double d_end = p.z() - s_.z_end_m;
  if (d_end - radius < skin && d_end > -reach && p.z() >= s_.z_start_m) {
    double zeta_e = s_.z_end_m - z0_ - c_ * psi_p;
    zeta_e -= s_.lead_m * std::nearbyint(zeta_e / s_.lead_m);
    const double rt = s_.tip_edge_radius_m;
    bool face = d_end >= 0.0;
    if (!face && in_flight_profile(rho_p, zeta_p, a, rt, rf, r_root_, r_tip_)) {
      face = true;
      for (int i = first_flight; i < out.size; ++i) {
        if (out.items[i].distance < 0.0 && -out.items[i].distance < -d_end) face = false;
      }
    }
    if (face && in_flight_profile(rho_p, zeta_e, a, rt, rf, r_root_, r_tip_)) {
      const Eigen::Vector3d x(p.x(), p.y(), s_.z_end_m);
      push(out, x, Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-omega_ * x.y(), omega_ * x.x(), 0.0), d_end,
           radius, SurfaceId::screw_flight_end);
    }
  }
  // The face's rim (convex edge with the swept surfaces): only within reach of the plane z_end.
  if (std::abs(d_end) < reach && rho_p + reach >= r_root_ && p.z() >= s_.z_start_m)
    flight_rim(p, rho_p, psi_p, cos_p, sin_p, radius, skin, out);
}

void ScrewBarrelGeometry::flight_rim(const Eigen::Vector3d& p, double rho_p, double psi_p, double cos_p,
                                     double sin_p, double radius, double skin, WallContacts& out) const {
  const double reach = radius + skin;
  const double h = p.z() - s_.z_end_m;
  // Angle (relative to the point) where the flight centre helicoid z0 + c psi reaches z_end, reduced like the
  // end face's zeta (the one end within half a turn); profile point zeta lies on the rim at de - zeta/c.
  double raw = s_.z_end_m - z0_ - c_ * psi_p;
  raw -= s_.lead_m * std::nearbyint(raw / s_.lead_m);
  const double de = raw / c_;
  // The rim spans |delta - de| <= (a + r_f)/|c|; horizontal distance >= rho_p sin(angular gap).
  const double gap = std::abs(de) - (half_b_ + s_.root_fillet_radius_m) / std::abs(c_);
  if (gap > 0.0 && (gap >= 0.5 * kPi ? rho_p : rho_p * std::sin(gap)) > reach) return;
  const Eigen::Vector3d pl(rho_p, 0.0, h);  // the point in its own frame (angle 0, plane z_end at 0)
  auto report = [&](const Eigen::Vector3d& xl, const Eigen::Vector3d& n_on_edge) {
    const Eigen::Vector3d v = pl - xl;
    const double d = v.norm();
    if (d - radius >= skin) return;
    const Eigen::Vector3d nl = d > 0.0 ? Eigen::Vector3d(v / d) : n_on_edge;
    const Eigen::Vector3d x(xl.x() * cos_p - xl.y() * sin_p, xl.x() * sin_p + xl.y() * cos_p, s_.z_end_m);
    const Eigen::Vector3d n(nl.x() * cos_p - nl.y() * sin_p, nl.x() * sin_p + nl.y() * cos_p, nl.z());
    push(out, x, n, Eigen::Vector3d(-omega_ * x.y(), omega_ * x.x(), 0.0), d, radius,
         SurfaceId::screw_flight_end_edge);
  };
  // Rim point at profile radius fr and relative angle dl, swept surface's profile normal (gr, gz).
  auto edge = [&](double fr, double dl, double gr, double gz) {
    const double sd = std::sin(dl), cd = std::cos(dl);
    const Eigen::Vector3d xl(fr * cd, fr * sd, 0.0);
    const Eigen::Vector3d ns = sweep_normal(gr, gz, fr, sd, cd, c_);
    if (in_edge_cone(pl - xl, ns)) report(xl, (ns + Eigen::Vector3d::UnitZ()).normalized());
  };
  const double reach2 = reach * reach - h * h;  // the horizontal distance must be below sqrt(reach2)
  for (const Piece& pc : pieces_) {
    // Lower bounds of the horizontal distance: |rho_p - rho_X|, and rho_p sin(angular gap) (the piece's rim
    // spans the angles de - zeta/c, zeta in [zeta_min, zeta_max]).
    const double gr = std::max(pc.rho_min - rho_p, rho_p - pc.rho_max);
    if (gr > 0.0 && gr * gr >= reach2) continue;
    const double a0 = de - pc.zeta_max / c_, a1 = de - pc.zeta_min / c_;
    const double ga = std::max({std::min(a0, a1), -std::max(a0, a1), 0.0});
    if (ga > 0.0) {
      const double gh = ga >= 0.5 * kPi ? rho_p : rho_p * std::sin(ga);
      if (gh * gh >= reach2) continue;
    }
    if (!pc.arc && pc.nz != 0.0) {
      // Flank: radial segment at the angle of zeta = +-a; foot rho_p cos(dl) (closed form).
      const double dl = de - pc.az / c_;
      const double lam = rho_p * std::cos(dl) - pc.ar;
      if (lam >= 0.0 && lam <= pc.len) edge(pc.ar + lam, dl, 0.0, pc.nz);
    } else if (!pc.arc) {
      // Tip: arc of the circle R_tip over the angles of |zeta| <= a - r_t; foot at the point's own angle.
      if (std::min(a0, a1) <= 0.0 && std::max(a0, a1) >= 0.0 && rho_p > 0.0) edge(r_tip_, 0.0, 1.0, 0.0);
    } else if (pc.radius > 0.0) {
      // Tip edge or root fillet: both rho and the angle vary along the rim curve; 1-D minimisation.
      double t;
      if (!rim_arc_foot(pc, rho_p, de, c_, t)) continue;
      const double ct = std::cos(t), st = std::sin(t), sg = pc.convex ? 1.0 : -1.0;
      edge(pc.ar + pc.radius * ct, de - (pc.az + pc.radius * st) / c_, sg * ct, sg * st);
    } else if (pc.convex) {
      // Sharp tip corner (r_t = 0): the rim is a vertex where the face meets the tip and the flank; its
      // normal cone is spanned by the three faces' normals.
      const double dl = de - pc.az / c_, sd = std::sin(dl), cd = std::cos(dl);
      const Eigen::Vector3d xl(pc.ar * cd, pc.ar * sd, 0.0);
      const Eigen::Vector3d n1 = sweep_normal(pc.wr, 0.0, pc.ar, sd, cd, c_);
      const Eigen::Vector3d n2 = sweep_normal(0.0, pc.wz, pc.ar, sd, cd, c_);
      if (in_vertex_cone(pl - xl, n1, n2)) report(xl, (n1 + n2 + Eigen::Vector3d::UnitZ()).normalized());
    }
    // A sharp root corner (r_f = 0) is a concave vertex of the rim: no point has its nearest point there.
  }
}

void ScrewBarrelGeometry::flight_image(double rho_p, double zeta_p, double shift, double cos_p, double sin_p,
                                       double z_base, double radius, double skin, WallContacts& out) const {
  const double reach = radius + skin;
  const double a = half_b_, rf = s_.root_fillet_radius_m;
  const double zeta = zeta_p - shift;
  // Every profile point of this image has |zeta| <= a + r_f: exact lower bound, skip the image if too far.
  if (axial_gap_bound(std::abs(zeta) - a - rf, rho_p, c_, r_root_) > reach) return;
  for (const Piece& pc : pieces_) {
    if (rho_p - reach > pc.rho_max || rho_p + reach < pc.rho_min) continue;  // |P - X| >= |rho_p - rho_X|
    const double gz = std::max(pc.zeta_min - zeta, zeta - pc.zeta_max);
    if (axial_gap_bound(gz, rho_p, c_, r_root_) > reach) continue;
    const SweepFoot f = sweep_piece(pc, rho_p, zeta, c_);
    if (!f.in_piece) continue;
    // Foot and point in the frame where the point sits at angle 0 and the flight image at zeta = 0.
    const double sp = f.sp, cp = f.cp;
    const Eigen::Vector3d xl(f.fr * cp, f.fr * sp, f.fz + c_ * f.psi);
    const Eigen::Vector3d pl(rho_p, 0.0, zeta);
    const Eigen::Vector3d nl = sweep_normal(f.gr, f.gz, f.fr, f.sp, f.cp, c_);
    const double dist = (pl - xl).dot(nl);
    if (dist - radius >= skin) continue;
    const double zx = xl.z() + z_base + shift;
    if (zx < s_.z_start_m || zx > s_.z_end_m) continue;
    if (dist < 0.0 && z_base + shift + zeta > s_.z_end_m) continue;  // beyond the flight's end: not inside it
    const Eigen::Vector3d x(xl.x() * cos_p - xl.y() * sin_p, xl.x() * sin_p + xl.y() * cos_p, zx);
    const Eigen::Vector3d n(nl.x() * cos_p - nl.y() * sin_p, nl.x() * sin_p + nl.y() * cos_p, nl.z());
    push(out, x, n, Eigen::Vector3d(-omega_ * x.y(), omega_ * x.x(), 0.0), dist, radius, pc.id);
  }
}

}  // namespace gt::feed
