// SPDX-License-Identifier: MIT
// Analytic screw and barrel of the feed section: exact closest point, normal, signed distance and wall
// velocity for a query sphere (docs/physics/screw-geometry-and-block-flow.md#analytic-helicoid,
// docs/screw-geometry.md).
//
// Frames. Lab frame: x horizontal, y up (gravity -y), z the screw axis, conveying toward +z. The screw
// frame is the lab frame turned about z by the screw angle phi(t) = omega t: p_screw = Rz(-phi) p_lab.
// The barrel (bore, grooves, hopper window) is fixed in the lab; the screw (root, flight) is fixed in the
// screw frame; query() takes a lab point and phi and returns everything in the lab frame.
//
// Screw. Flight-tip radius R_tip = D/2, root radius R_s = D/2 - h, bore R_b = D/2 + delta_f. One flight,
// lead t, c = t/(2 pi) (negative for a left-handed screw). Every screw surface is invariant under the helical
// motion (turn by a, shift by c a), so it is the helical sweep X(s, psi) = (rho(s) cos psi, rho(s) sin psi,
// zeta(s) + c psi + z0) of a 2-D profile (rho(s), zeta(s)) in the meridional half-plane:
//   flank faces    zeta = +-a, a = b/2 the half axial width: the helicoids of the page cited above;
//   flight tip     rho = R_tip, |zeta| <= a - r_t;     root   rho = R_s, |zeta| >= a + r_f;
//   tip edges      circular arcs of radius r_t (convex), root fillets arcs of radius r_f (concave), tangent
//                  to the flanks, tip and root in the profile, so the surface is G1 (no force jumps); a zero
//                  radius gives a sharp edge (the edge helix is then a piece of its own).
// e (flight_width) is the width normal to the flight at the tip radius: b = e / cos(theta(R_tip)), so the
// normal width at radius rho is b cos(theta(rho)), slightly less than e below the tip.
// Distance (exact). For a point at (rho_p, psi_p, z) reduce its axial offset from the flight's centre
// helicoid modulo t, zeta_p in [-t/2, t/2), and turn it to psi = 0. The squared distance to the surface
// point at angle psi with profile point (rho, zeta) is
//   |P - X|^2 = rho_p^2 sin^2 psi + |Q(psi) - (rho, zeta)|^2,   Q(psi) = (rho_p cos psi, zeta_p - c psi),
// so for each profile piece (line or arc, whose 2-D distance is closed-form) the closest point is the 1-D
// minimum over psi, found by safeguarded Newton to machine precision. For a flank this is the helicoid
// result: d^2 = min_psi rho_p^2 sin^2 psi + (c psi - Delta)^2, foot at rho = rho_p cos psi* (NOT the same
// rho: the radial generator lies in the surface, but the foot moves inward by rho_p (1 - cos psi*)). A piece
// reports a contact only if its foot lies inside the piece (its Voronoi region), so convex edges give one
// contact and concave corners (sharp or filleted) may give two. Both flight images bracketing the point (this
// turn and the next) are tested.
// Flight end. The flight solid is the swept solid cut by the half-space z <= z_end: swept feet beyond z_end
// are dropped, and the end face is the plane z_end over the profile region (profile point zeta at the angle
// psi_e - zeta/c, where the centre helicoid reaches z0 + c psi_e = z_end, reduced like the point's zeta). The
// face reports a point beyond z_end that projects into it, and a centre inside the flight within reach below
// z_end whose nearest boundary it is (negative distance: a sunk-in granule is pushed back out through the
// face). Its rim, where it meets the swept surfaces, is a convex edge everywhere (a knife edge of the helix
// angle at the trailing flank, nearly flat at the pushing one): each profile piece maps to a rim curve in the
// plane (flanks: radial segments, tip: an arc of R_tip, both closed form; tip edges and fillets: 1-D minimum
// of |P - X(t)|^2 over the arc angle, samples then safeguarded Newton to machine precision; a sharp tip
// corner is a vertex). The rim reports (distance |P - X*|, normal (P - X*)/|P - X*|) iff P - X* lies strictly
// inside the normal cone of +z and the swept surface's normal at X* (of both swept normals at a vertex):
// exactly where neither the face nor the swept piece claims the point, so the distance is continuous (and C1
// outside).
//
// Barrel. Bore cylinder R_b (fluid inside). Optional grooves over [z_begin, z_end]: n rectangular grooves of
// circumferential width w at the bore (angular half-width beta = w/(2 R_b)) and depth d_g, axial or helical
// (lead t_g). Side walls are ruled by radial lines (half-planes, or helicoids of lead t_g), floor the
// cylinder R_b + d_g, end walls the planes z = z_begin, z_end; edges are sharp: the lips at the bore are
// line/helix/arc edges with their own contacts; concave corners inside the groove give two contacts.
// Hopper window: over [z_begin, z_end] and lab angles within +-alpha of +y the bore is absent (no barrel
// contact); the window's rim (two axial lines, two arcs) is a sharp edge and reports a hopper_edge contact.
// Rounded hopper edge (edge_radius r > 0; docs/screw-geometry.md#rounded-hopper-edge): the window's walls
// above the bore are the vertical planes x = +-a, a = R_b sin(alpha), and the planes z = z_begin, z_end (the
// feed run's hopper walls); the barrel is the solid S = {rho >= R_b} minus the hopper prism H = {|x| <= a,
// z_begin <= z <= z_end, y >= 0}, and the rounded barrel is its opening by a ball of radius r: the union of
// the balls of radius r inside S. Its convex edges become fillets of radius r tangent to both faces (G1);
// its concave hopper corners stay sharp. Exactly: the ball centres form E = {rho >= R = R_b + r} minus
// (H + ball r), whose edge is the G1 curve K: the axial lines (+-(a + r), C_y, z), C_y = sqrt(R^2 - (a+r)^2)
// (fillet = cylinder of radius r), the arcs rho = R, z = z_end + r (and z_begin - r where the window does not
// start at the end plate) over |x| <= a (fillet = torus section), and at the four corners the curves
// x = +-(a + r cos phi), z - z_end = r sin phi, rho = R, phi in [0, pi/2] (fillet = the pipe of radius r
// about them: the corner blend). Distance of a centre P from the fillet = |P - K*| - r, K* the nearest point
// of K (line: projection; arc: P's azimuth; corner curve: samples then safeguarded Newton on the 1-D minimum,
// to machine precision); normal (P - K*)/|P - K*|. Dispatch as for the sharp rim: where the radial
// projection R e_rho(P) of P lies off E (within r of the hopper prism: the window widened by the fillet),
// the fillet reports one hopper_edge contact and the bore none; elsewhere the bore. On that boundary the two
// distances are equal (K lies on the cylinder R), so the barrel's distance is continuous and the gap bounds
// of the surface groups stay lower bounds; every fillet point has rho >= R_b (may_touch unchanged). r = 0 is
// the sharp rim above, evaluated by the same code as before (bit for bit). The window's flat walls begin at
// the fillet's tangent lines: rho = hopper_side_wall_radius() on the side planes, R_b + r on the end planes.
// Outlet flange (optional, OutletFlange): the bore ends at z = z_f in the barrel's flange face, the plane
// z = z_f (fluid side z > z_f) for rho >= R_b; their edge, the circle rho = R_b at z_f, is sharp and has its
// own contact (the lip). Voronoi regions: bore for z <= z_f, face for rho >= R_b and z >= z_f, lip for
// rho < R_b and z > z_f (distance hypot(R_b - rho, z - z_f)). All three are SurfaceId::barrel_flange but the
// bore, which stays SurfaceId::barrel. The root goes on beyond z_f.
// End plate: the plane z = z_start (fluid side z > z_start) over the annulus R_s <= rho <= R_b.
// Wall velocity: omega x r for screw surfaces (and the end plate if it turns), zero for the barrel.
#pragma once

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>

namespace gt::feed {

enum class SurfaceId : std::uint8_t {
  barrel,
  barrel_groove_floor,
  barrel_groove_wall,
  barrel_groove_lip,
  barrel_groove_end,
  hopper_edge,
  barrel_flange,  ///< the barrel's outlet flange (face z = bore_end beyond the bore) and its lip
  end_plate,
  screw_root,
  screw_flight_flank_push,
  screw_flight_flank_trail,
  screw_flight_tip,
  screw_flight_tip_edge_push,
  screw_flight_tip_edge_trail,
  screw_flight_root_fillet_push,
  screw_flight_root_fillet_trail,
  screw_flight_end,       ///< flat end face of the flight at z_end
  screw_flight_end_edge,  ///< the rim of that face: its edges with the swept flight surfaces
  count
};
const char* to_string(SurfaceId s);
/// Surfaces fixed to the screw (root and flight). The end plate is listed with the barrel; it turns only if
/// ScrewParams::end_plate_turns.
inline bool is_screw_surface(SurfaceId s) {
  return s >= SurfaceId::screw_root && s < SurfaceId::count;
}
inline bool is_flight_surface(SurfaceId s) {
  return s > SurfaceId::screw_root && s < SurfaceId::count;
}

/// Partner classes of the energy ledger's power split (docs/design.md#summary-keys: barrel, screw_root,
/// screw_flight).
enum class WallPartner : std::uint8_t { barrel, screw_root, screw_flight, end_plate };
inline WallPartner wall_partner(SurfaceId s) {
  if (s == SurfaceId::end_plate) return WallPartner::end_plate;
  if (s == SurfaceId::screw_root) return WallPartner::screw_root;
  return is_flight_surface(s) ? WallPartner::screw_flight : WallPartner::barrel;
}

/// One wall contact candidate of a sphere, in the lab frame.
struct WallContact {
  Eigen::Vector3d point;          ///< closest point on the surface [m]
  Eigen::Vector3d normal;         ///< unit normal, from the surface into the granule side
  Eigen::Vector3d wall_velocity;  ///< velocity of the surface at `point` [m/s]
  double distance;  ///< signed distance of the sphere centre from the surface [m] (> 0 granule side)
  double gap;       ///< distance - radius [m]; contact if < 0
  SurfaceId surface;
};

/// Fixed-capacity result list (no allocation in the hot path).
struct WallContacts {
  static constexpr int kCapacity = 32;
  std::array<WallContact, kCapacity> items;
  int size = 0;
  bool overflow = false;  ///< more candidates than kCapacity (never expected; reported, not silent)
  void clear() {
    size = 0;
    overflow = false;
  }
  const WallContact* begin() const { return items.data(); }
  const WallContact* end() const { return items.data() + size; }
};

struct ScrewParams {
  double diameter_m = 0.0;            ///< D, flight-tip diameter [m]
  double channel_depth_m = 0.0;       ///< h; root radius R_s = D/2 - h [m]
  double lead_m = 0.0;                ///< t [m]
  double flight_width_m = 0.0;        ///< e, normal to the flight at the tip radius [m]
  double clearance_m = 0.0;           ///< delta_f, radial flight clearance; bore R_b = D/2 + delta_f [m]
  double tip_edge_radius_m = 0.0;     ///< r_t, flank-tip rounding (0 = sharp) [m]
  double root_fillet_radius_m = 0.0;  ///< r_f, flank-root fillet (0 = sharp) [m]
  double z_start_m = 0.0;             ///< upstream end plate [m]
  double z_end_m = 0.0;               ///< flight ends here in a flat face (root and bore go on) [m]
  double flight_phase_rad = 0.0;      ///< screw-frame angle of the flight centre at z = z_start
  bool right_handed = true;
  double speed_rev_s = 0.0;      ///< N > 0; the turning sense is chosen so the screw conveys toward +z
  bool end_plate_turns = false;  ///< end plate is a shoulder of the screw (else fixed, part of the housing)
};

enum class GrooveKind { none, axial, helical };
struct GrooveParams {
  GrooveKind kind = GrooveKind::none;
  int count = 0;
  double width_m = 0.0;  ///< circumferential width at the bore [m]
  double depth_m = 0.0;  ///< [m]
  double z_begin_m = 0.0, z_end_m = 0.0;
  double lead_m = 0.0;     ///< helical grooves: lead (sign = handedness, > 0 right-handed) [m]
  double phase_rad = 0.0;  ///< lab angle of groove 0's centre at z_begin
};

struct HopperWindow {
  bool enabled = false;
  double z_begin_m = 0.0, z_end_m = 0.0;
  double half_angle_rad = 0.0;  ///< the window spans lab angles pi/2 +- half_angle (about +y)
  double edge_radius_m = 0.0;  ///< r, fillet of the edges between the bore and the window's walls (0 = sharp)
};

/// The bore ends at z_m in the barrel's outlet flange (a seat for an outlet plate beyond it).
struct OutletFlange {
  bool enabled = false;
  double z_m = 0.0;  ///< [m], at or beyond the flight's end, the hopper window and the grooves
};

namespace detail {
/// A piece of the 2-D profile in the (rho, zeta) half-plane: a line segment or a circular arc.
struct ProfilePiece {
  bool arc = false;
  double ar = 0.0, az = 0.0;  ///< line: start point; arc: centre
  double tr = 0.0, tz = 0.0;  ///< line: unit tangent
  double len = 0.0;           ///< line: length
  double nr = 0.0, nz = 0.0;  ///< line: unit normal into the fluid
  double radius = 0.0;        ///< arc
  bool convex = true;         ///< arc: solid inside the circle
  double wr = 0.0, wz = 0.0;  ///< arc: Voronoi wedge, u_rho * wr >= 0 and u_zeta * wz >= 0
  double rho_min = 0.0, rho_max = 0.0, zeta_min = 0.0, zeta_max = 0.0;  ///< bounding box in the profile plane
  SurfaceId id = SurfaceId::count;
};
}  // namespace detail

/// Lab <-> screw frame (rotation about z by the screw angle phi).
Eigen::Vector3d lab_to_screw(const Eigen::Vector3d& p_lab, double phi);
Eigen::Vector3d screw_to_lab(const Eigen::Vector3d& p_screw, double phi);

/// The parts of a ScrewBarrelGeometry query: a caller that knows a part is far (a lower bound of its gap)
/// leaves it out; the other parts' results are the same, in the same order.
struct QueryParts {
  bool barrel = true;  ///< bore, grooves, hopper rim, end plate, flange
  bool root = true;    ///< the screw's root cylinder
  bool flight = true;  ///< the flight: flanks, tip, edges, fillets, end face and its rim
};

class ScrewBarrelGeometry {
 public:
  /// Throws std::invalid_argument naming the inconsistent parameter.
  ScrewBarrelGeometry(const ScrewParams& screw, const GrooveParams& grooves = {},
                      const HopperWindow& window = {}, const OutletFlange& flange = {});

  const ScrewParams& screw() const { return s_; }
  const GrooveParams& grooves() const { return g_; }
  const HopperWindow& window() const { return w_; }
  const OutletFlange& flange() const { return f_; }
  double omega() const { return omega_; }  ///< signed angular velocity about +z [rad/s]
  double c() const { return c_; }          ///< t/(2 pi), signed by handedness [m/rad]
  double root_radius() const { return r_root_; }
  double tip_radius() const { return r_tip_; }
  double bore_radius() const { return r_bore_; }
  double flight_half_axial_width() const { return half_b_; }
  /// rho at which the window's side planes x = +-R_b sin(alpha) become flat (their tangent line with the
  /// fillet; R_b for a sharp edge); the end planes' is R_b + edge radius. The hopper's plane walls act from
  /// there (a plane acting below it overlaps the fillet).
  double hopper_side_wall_radius() const { return std::hypot(fillet_a_, fillet_cy_); }
  double hopper_end_wall_radius() const { return r_bore_ + w_.edge_radius_m; }

  /// docs/physics/screw-geometry-and-block-flow.md#geometry: the flight clearance must be smaller than the
  /// smallest sphere radius (pellets must not wedge into the gap). Throws std::invalid_argument saying what
  /// to change.
  void check_sphere_radius(double smallest_sphere_radius_m) const;

  /// Cheap conservative test: can a sphere (centre p_lab, radius r) come within `skin` of any wall at screw
  /// angle phi? False means query() would return nothing (an exact lower bound is used for the flight).
  bool may_touch(const Eigen::Vector3d& p_lab, double radius, double phi, double skin = 0.0) const;

  /// Whether a point (lab frame, screw angle phi) lies inside the flight's solid, |zeta| < a between root
  /// and tip over the screw's length (zeta: the axial offset from the flight's centre helicoid). query()
  /// reports the surfaces within reach of a sphere's surface, so it does not report a sphere wholly inside
  /// the flight; insertion tests this too.
  bool inside_flight(const Eigen::Vector3d& p_lab, double phi) const;

  /// All wall candidates with gap < skin, appended to out (lab frame). phi: screw angle.
  void query(const Eigen::Vector3d& p_lab, double radius, double phi, WallContacts& out, double skin = 0.0,
             QueryParts parts = QueryParts()) const;
  /// Screw surfaces only (root, flight), in the screw frame (velocity omega x r in the screw frame).
  void query_screw(const Eigen::Vector3d& p_screw, double radius, WallContacts& out, double skin = 0.0,
                   QueryParts parts = QueryParts()) const;
  /// Barrel, grooves, hopper rim, end plate, in the lab frame; all at rest here (a turning end plate gets
  /// its velocity omega x r in query()).
  void query_barrel(const Eigen::Vector3d& p_lab, double radius, WallContacts& out, double skin = 0.0) const;

 private:
  void flight_image(double rho_p, double zeta_p, double shift, double cos_p, double sin_p, double z_base,
                    double radius, double skin, WallContacts& out) const;
  void flight_rim(const Eigen::Vector3d& p, double rho_p, double psi_p, double cos_p, double sin_p,
                  double radius, double skin, WallContacts& out) const;
  void grooves(const Eigen::Vector3d& p, double rho, double theta, double radius, double skin,
               WallContacts& out, bool& bore_in_groove) const;
  void hopper_rim(const Eigen::Vector3d& p, double rho, double radius, double skin, WallContacts& out) const;
  bool in_fillet_zone(double z, double ct, double st) const;
  void hopper_fillet(const Eigen::Vector3d& p, double radius, double skin, WallContacts& out) const;
  void init_fillet();
  bool in_window(double theta, double z) const;

  ScrewParams s_;
  GrooveParams g_;
  HopperWindow w_;
  OutletFlange f_;
  double omega_ = 0.0, c_ = 0.0, r_root_ = 0.0, r_tip_ = 0.0, r_bore_ = 0.0, half_b_ = 0.0;
  double z0_ = 0.0;                               ///< flight centre helicoid z = z0 + c psi (screw frame)
  double c_g_ = 0.0;                              ///< groove lead / (2 pi) (helical)
  double beta_ = 0.0;                             ///< groove angular half-width
  std::array<detail::ProfilePiece, 7> pieces_{};  ///< flight profile: flanks, tip, tip edges, root fillets
  // rounded hopper edge: a = R_b sin(alpha), the fillet's axial centre lines at (+-(a + r), C_y); the
  // window's z range widened by the fillet; whether z_begin is an edge (the window starts downstream of the
  // end plate)
  double fillet_a_ = 0.0, fillet_cy_ = 0.0, fillet_z_lo_ = 0.0, fillet_z_hi_ = 0.0;
  bool fillet_upstream_ = false;
};

/// Derived quantities for `granutherm check` (docs/physics/seed-parameters.md#consistency-checks,
/// docs/physics/screw-geometry-and-block-flow.md#geometry).
struct ScrewDerived {
  double helix_angle_barrel_rad;  ///< theta(R_b) = atan(t / (2 pi R_b))
  double helix_angle_tip_rad;     ///< theta(D/2)
  double helix_angle_mean_rad;    ///< theta((D - h)/2)
  double helix_angle_root_rad;    ///< theta(R_s)
  double channel_width_barrel_m;  ///< W = t cos(theta) - e at R_b
  double channel_width_mean_m;
  double channel_width_root_m;
  double flight_axial_width_m;  ///< b = e / cos(theta(D/2))
  double pi_n;                  ///< Pi_N = N D sqrt(rho/G), N in rev/s
  double annulus_area_m2;       ///< pi (R_b^2 - R_s^2)
  double channel_area_m2;       ///< annulus minus the flight's axial cross-section (per unit lead, averaged)
  double channel_volume_per_turn_m3;  ///< free volume of one lead, flight and fillets subtracted exactly
};
ScrewDerived derived_quantities(const ScrewParams& s, double granule_density_kg_m3, double shear_modulus_pa);

}  // namespace gt::feed
