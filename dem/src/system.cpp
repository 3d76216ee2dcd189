// SPDX-License-Identifier: MIT
// System: neighbor search (linked cells + Verlet skin, periodic images as shift codes), contact kernels,
// velocity Verlet, energy ledger. See system.hpp for the scheme and contact_laws.hpp for the force laws.
#include "granutherm/dem/system.hpp"

#include <omp.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "contact_laws.hpp"
// common/error.hpp's SimulationError(std::string) trips GCC 12 -Wmissing-field-initializers (designated
// init).
#include "granutherm/common/error.hpp"
#include "granutherm/dem/geometry/screw_geometry.hpp"

namespace gt::dem {

namespace {

constexpr uint8_t kNoShift = 13;     // code of (0,0,0)
constexpr uint8_t kNoSurface = 255;  // wall slot of a plane/cylinder wall (no SurfaceId)
constexpr int kSurfaceCount = static_cast<int>(SurfaceId::count);
static_assert(kSurfaceCount == 18, "screw_wall_of_surface_ has 18 entries");
static_assert(kSurfaceCount <= 32, "screw_neighbours' masks are 32 bits");

inline Eigen::Vector3d to_eigen(const Vec3& v) {
  return {v.x, v.y, v.z};
}
inline Vec3 from_eigen(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Surfaces a contact can pass to from surface s without leaving the skin (neighbouring pieces of the
// profile, corners of the barrel); their slots are created with the reported ones, so a contact that crosses
// a Voronoi boundary between rebuilds still has a slot. Bit k = SurfaceId k.
constexpr uint32_t bit(SurfaceId s) {
  return 1u << static_cast<int>(s);
}
uint32_t screw_neighbours(SurfaceId s) {
  using S = SurfaceId;
  const uint32_t flight = bit(S::screw_flight_flank_push) | bit(S::screw_flight_flank_trail) |
                          bit(S::screw_flight_tip) | bit(S::screw_flight_tip_edge_push) |
                          bit(S::screw_flight_tip_edge_trail) | bit(S::screw_flight_root_fillet_push) |
                          bit(S::screw_flight_root_fillet_trail) | bit(S::screw_flight_end) |
                          bit(S::screw_flight_end_edge);
  switch (s) {
    case S::barrel:
      return bit(S::barrel_groove_lip) | bit(S::hopper_edge) | bit(S::end_plate) | bit(S::barrel_flange);
    case S::barrel_flange:
      return bit(S::barrel);
    case S::barrel_groove_floor:
      return bit(S::barrel_groove_wall) | bit(S::barrel_groove_end);
    case S::barrel_groove_wall:
      return bit(S::barrel_groove_lip) | bit(S::barrel_groove_floor) | bit(S::barrel_groove_end);
    case S::barrel_groove_lip:
      return bit(S::barrel) | bit(S::barrel_groove_wall);
    case S::barrel_groove_end:
      return bit(S::barrel) | bit(S::barrel_groove_floor) | bit(S::barrel_groove_wall);
    case S::hopper_edge:
      return bit(S::barrel);
    case S::end_plate:
      return bit(S::barrel) | bit(S::screw_root) | bit(S::screw_flight_flank_push) |
             bit(S::screw_flight_flank_trail);
    case S::screw_root:
      return bit(S::screw_flight_root_fillet_push) | bit(S::screw_flight_root_fillet_trail) |
             bit(S::screw_flight_flank_push) | bit(S::screw_flight_flank_trail) | bit(S::end_plate) |
             bit(S::screw_flight_end) | bit(S::screw_flight_end_edge);
    case S::screw_flight_flank_push:
      return bit(S::screw_root) | bit(S::screw_flight_root_fillet_push) | bit(S::screw_flight_tip_edge_push) |
             bit(S::screw_flight_tip) | bit(S::screw_flight_end) | bit(S::screw_flight_end_edge) |
             bit(S::end_plate);
    case S::screw_flight_flank_trail:
      return bit(S::screw_root) | bit(S::screw_flight_root_fillet_trail) |
             bit(S::screw_flight_tip_edge_trail) | bit(S::screw_flight_tip) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge) | bit(S::end_plate);
    case S::screw_flight_tip:
      return bit(S::screw_flight_tip_edge_push) | bit(S::screw_flight_tip_edge_trail) |
             bit(S::screw_flight_flank_push) | bit(S::screw_flight_flank_trail) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_tip_edge_push:
      return bit(S::screw_flight_flank_push) | bit(S::screw_flight_tip) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_tip_edge_trail:
      return bit(S::screw_flight_flank_trail) | bit(S::screw_flight_tip) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_root_fillet_push:
      return bit(S::screw_root) | bit(S::screw_flight_flank_push) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_root_fillet_trail:
      return bit(S::screw_root) | bit(S::screw_flight_flank_trail) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_end:
    case S::screw_flight_end_edge:
      return flight | bit(S::screw_root);
    case S::count:
      break;
  }
  return 0;
}

// Candidate screw slots of one sphere: (surface, occurrence) of every query result within the skin
// (occurrence = how many earlier results have the same surface), plus occurrence 0 of the neighbouring
// surfaces not reported. Deterministic (a pure function of position, radius, angle). Returns the count.
struct ScrewCandidates {
  std::array<uint8_t, 64> surf{}, occ{};
  int n = 0;
};
void screw_candidates(const ScrewBarrelGeometry& g, const Vec3& x, double r, double phi, double skin,
                      ScrewCandidates& out) {
  out.n = 0;
  if (!g.may_touch(to_eigen(x), r, phi, skin)) return;
  WallContacts wc;
  g.query(to_eigen(x), r, phi, wc, skin);
  std::array<uint8_t, kSurfaceCount> seen{};
  uint32_t reported = 0, extra = 0;
  for (const WallContact& c : wc) {
    const int k = static_cast<int>(c.surface);
    if (out.n < 64) out.surf[out.n] = static_cast<uint8_t>(k), out.occ[out.n] = seen[k], ++out.n;
    ++seen[k];
    reported |= 1u << k;
    extra |= screw_neighbours(c.surface);
  }
  extra &= ~reported;
  for (int k = 0; k < kSurfaceCount && out.n < 64; ++k)
    if (extra & (1u << k)) out.surf[out.n] = static_cast<uint8_t>(k), out.occ[out.n] = 0, ++out.n;
}

// Index of the occ-th result with surface `surf` in wc, or -1.
inline int find_surface(const WallContacts& wc, uint8_t surf, uint8_t occ) {
  int seen = 0;
  for (int k = 0; k < wc.size; ++k)
    if (static_cast<uint8_t>(wc.items[k].surface) == surf && seen++ == occ) return k;
  return -1;
}

// Signed distance of x from a plane wall; +infinity where a clipped (hopper) plane does not act.
inline double plane_distance(const Wall& W, const Vec3& x) {
  const double d = dot(x - W.point, W.normal);
  if (W.clip_bore_radius > 0.0) {
    const Vec3 foot = x - d * W.normal;
    if (!(foot.y > 0.0 && foot.x * foot.x + foot.y * foot.y > W.clip_bore_radius * W.clip_bore_radius) ||
        x.z > W.clip_z_max)
      return std::numeric_limits<double>::infinity();
  }
  return d;
}

// Arguments of a sphere to add (add_particle, the spheres of add_body).
void check_sphere(const char* what, long long id, int material, int nmat, double radius) {
  if (id < 0) throw std::invalid_argument(std::string(what) + ": ids must be >= 0");
  if (material < 0 || material >= nmat) throw std::invalid_argument(std::string(what) + ": unknown material");
  if (!(radius > 0)) throw std::invalid_argument(std::string(what) + ": radius must be > 0");
}

constexpr int kParallelMin = 2000;  // below this many particles, loops run serially (fork/join costs more)

template <class T>
void permute(std::vector<T>& v, const std::vector<int>& order) {
  std::vector<T> out(order.size());
  for (size_t k = 0; k < order.size(); ++k) out[k] = v[order[k]];
  v.swap(out);
}

// Per-thread accumulator block, padded to its own cache lines.
struct AccLayout {
  int ncls = 1, nwalls = 0;
  int diss(int cls, int mech) const { return cls * kNumMechanisms + mech; }
  int drive(int w) const { return ncls * kNumMechanisms + w; }
  int elastic() const { return ncls * kNumMechanisms + nwalls; }
  int kinetic() const { return elastic() + 1; }
  int rotational() const { return elastic() + 2; }
  int potential() const { return elastic() + 3; }
  int touching() const { return elastic() + 4; }
  int zone_work() const { return elastic() + 5; }
  int zone_force() const { return elastic() + 6; }
  int stride() const { return (elastic() + 7 + 7) / 8 * 8 + 8; }
};

// First failure seen by a thread (checked after the parallel region; never thrown inside it).
struct Failure {
  int kind = 0;  // 0 none, 1 overlap pair, 2 overlap wall, 3 NaN, 4 out of domain
  int particle = -1, other = -1;
  double value = 0.0;
};

// Large overlaps that did not stop the run (System::overlap_stats): per thread, reduced after the pass.
struct LargeOverlaps {
  double max_fraction = 0.0;
  long long contact_steps = 0;
};

}  // namespace

double EnergyLedger::total_dissipated() const {
  double s = 0.0;
  for (const auto& c : dissipated)
    for (double d : c) s += d;
  return s;
}

double EnergyLedger::total_wall_work() const {
  double s = 0.0;
  for (double w : wall_work) s += w;
  return s;
}

Wall Wall::plane(Vec3 point, Vec3 normal, int material, std::string name) {
  const double n = norm(normal);
  if (!(n > 0)) throw std::invalid_argument("Wall::plane: normal must be non-zero");
  Wall w;
  w.shape = Shape::plane;
  w.point = point;
  w.normal = (1.0 / n) * normal;
  w.material = material;
  w.name = std::move(name);
  return w;
}

Wall Wall::cylinder(Vec3 point, Vec3 axis, double radius, bool granules_inside, int material,
                    std::string name) {
  const double n = norm(axis);
  if (!(n > 0) || !(radius > 0))
    throw std::invalid_argument("Wall::cylinder: need a non-zero axis, radius > 0");
  Wall w;
  w.shape = granules_inside ? Shape::cylinder_inside : Shape::cylinder_outside;
  w.point = point;
  w.normal = (1.0 / n) * axis;
  w.radius = radius;
  w.material = material;
  w.name = std::move(name);
  return w;
}

Wall& Wall::with_servo_stops(double offset_min, double offset_max) {
  const double off = dot(point, normal);
  if (!(offset_min <= off && off <= offset_max))
    throw std::invalid_argument("servo stops: the wall's offset along its normal must lie between them");
  servo_offset_min = offset_min;
  servo_offset_max = offset_max;
  return *this;
}

Wall& Wall::with_servo(double target_force, double vmax, double kp) {
  if (shape != Shape::plane) throw std::invalid_argument("servo: only plane walls can be servo-controlled");
  if (!(target_force > 0) || !(vmax > 0) || !(kp > 0))
    throw std::invalid_argument("servo: target force, v_max and kp must be > 0");
  servo = true;
  servo_target_force = target_force;
  servo_vmax = vmax;
  servo_kp = kp;
  return *this;
}

System::System(SystemConfig config, MaterialTable materials) : cfg_(config), mats_(std::move(materials)) {
  if (!(cfg_.dt > 0)) throw std::invalid_argument("SystemConfig.dt must be > 0 (see compute_time_step)");
  if (cfg_.skin < 0) throw std::invalid_argument("SystemConfig.skin must be >= 0");
  for (int k = 0; k < 3; ++k)
    if (!(cfg_.box.hi[k] > cfg_.box.lo[k])) throw std::invalid_argument("SystemConfig.box: need hi > lo");
  const int nm = mats_.size();
  pconst_.resize(static_cast<size_t>(nm * nm));
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      const Material& A = mats_[a];
      const Material& B = mats_[b];
      const PairProperties& pp = mats_.pair(a, b);
      PairConst& c = pconst_[a * nm + b];
      c.estar = 1.0 / ((1 - A.poisson_ratio * A.poisson_ratio) / A.youngs_modulus() +
                       (1 - B.poisson_ratio * B.poisson_ratio) / B.youngs_modulus());
      c.gstar = 1.0 / ((2 - A.poisson_ratio) / A.shear_modulus + (2 - B.poisson_ratio) / B.shear_modulus);
      const double le = std::log(pp.restitution);
      c.beta = le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
      c.ct = std::sqrt(4.0 * c.gstar / c.estar);
      c.mu = pp.friction;
      c.mur = pp.rolling_friction;
      c.ky = 5.0 * std::min(A.yield_strength, B.yield_strength);
      c.inv_e2 = 1.0 / (pp.restitution * pp.restitution);
    }
  for (int sx = -1; sx <= 1; ++sx)
    for (int sy = -1; sy <= 1; ++sy)
      for (int sz = -1; sz <= 1; ++sz) {
        const Vec3 L = cfg_.box.hi - cfg_.box.lo;
        shifts_[(sx + 1) * 9 + (sy + 1) * 3 + (sz + 1)] = {sx * L.x, sy * L.y, sz * L.z};
      }
  ledger_.dissipated.assign(1, {0, 0, 0, 0});
}

int System::add_wall(const Wall& w) {
  if (w.material < 0 || w.material >= mats_.size()) throw std::invalid_argument("add_wall: unknown material");
  if (ledger_started_) throw std::logic_error("add_wall: add walls before the first step");
  walls_.push_back(w);
  wall_point_at_rebuild_.push_back(w.point);
  wall_force_.push_back({});
  wall_moment_.push_back({});
  ledger_.dissipated.push_back({0, 0, 0, 0});
  ledger_.wall_work.push_back(0.0);
  need_rebuild_ = true;
  return num_walls() - 1;
}

ScrewWalls System::add_screw_barrel(const ScrewBarrelGeometry& geometry, std::array<int, 4> materials) {
  if (screw_) throw std::logic_error("add_screw_barrel: the System already has a screw");
  if (ledger_started_) throw std::logic_error("add_screw_barrel: add the screw before the first step");
  for (int m : materials)
    if (m < 0 || m >= mats_.size()) throw std::invalid_argument("add_screw_barrel: unknown material");
  screw_ = std::make_shared<const ScrewBarrelGeometry>(geometry);
  const Vec3 wz{0, 0, screw_->omega()};
  auto partner = [&](const char* name, int material, bool turns) {
    Wall w;
    w.shape = Wall::Shape::screw_partner;
    w.name = name;
    w.material = material;
    w.point = {0, 0, 0};
    w.normal = {0, 0, 1};
    w.omega = turns ? wz : Vec3{};
    return add_wall(w);
  };
  screw_walls_.barrel = partner("barrel", materials[0], false);
  screw_walls_.screw_root = partner("screw_root", materials[1], true);
  screw_walls_.screw_flight = partner("screw_flight", materials[2], true);
  screw_walls_.end_plate = partner("end_plate", materials[3], screw_->screw().end_plate_turns);
  for (int k = 0; k < static_cast<int>(SurfaceId::count); ++k) {
    switch (wall_partner(static_cast<SurfaceId>(k))) {
      case WallPartner::barrel:
        screw_wall_of_surface_[k] = screw_walls_.barrel;
        break;
      case WallPartner::screw_root:
        screw_wall_of_surface_[k] = screw_walls_.screw_root;
        break;
      case WallPartner::screw_flight:
        screw_wall_of_surface_[k] = screw_walls_.screw_flight;
        break;
      case WallPartner::end_plate:
        screw_wall_of_surface_[k] = screw_walls_.end_plate;
        break;
    }
  }
  return screw_walls_;
}

double System::screw_angle() const {
  return screw_ ? screw_->omega() * time_ : 0.0;
}

int System::append_sphere(long long id, int material, double radius, Vec3 x, Vec3 v, Vec3 omega, double m,
                          double I) {
  p_.id.push_back(id);
  p_.material.push_back(material);
  p_.radius.push_back(radius);
  p_.mass.push_back(m);
  p_.inv_mass.push_back(1.0 / m);
  p_.inertia.push_back(I);
  p_.inv_inertia.push_back(1.0 / I);
  p_.x.push_back(x);
  p_.v.push_back(v);
  p_.omega.push_back(omega);
  p_.force.push_back({});
  p_.torque.push_back({});
  p_.body.push_back(-1);
  p_.zone_force.push_back(0.0);
  x0_.push_back(x);
  need_rebuild_ = true;
  return static_cast<int>(p_.size()) - 1;
}

int System::add_particle(long long id, int material, double radius, Vec3 x, Vec3 v, Vec3 omega) {
  check_sphere("add_particle", id, material, mats_.size(), radius);
  const double m = mats_[material].density * 4.0 / 3.0 * std::numbers::pi * radius * radius * radius;
  const double I = 0.4 * m * radius * radius;
  const int i = append_sphere(id, material, radius, x, v, omega, m, I);
  if (ledger_started_)  // inserted into a running system: its energy enters from outside
    ledger_.carried_in += 0.5 * m * dot(v, v) + 0.5 * I * dot(omega, omega) - m * dot(cfg_.gravity, x);
  return i;
}

int System::add_body(long long first_id, int material, const BodyShape& shape, Vec3 x, Quat q, Vec3 v,
                     Vec3 omega) {
  for (size_t k = 0; k < shape.radius.size(); ++k)
    check_sphere("add_body", first_id + static_cast<long long>(k), material, mats_.size(), shape.radius[k]);
  const int b = bodies_.add(first_id, shape, x, q, v, omega);
  const double imin = std::min({shape.inertia.x, shape.inertia.y, shape.inertia.z});
  for (size_t k = 0; k < shape.offset.size(); ++k) {
    const Vec3 r = rotate(bodies_.orientation(b), shape.offset[k]);
    const int i = append_sphere(first_id + static_cast<long long>(k), material, shape.radius[k], x + r,
                                v + cross(omega, r), omega, shape.mass, imin);
    p_.body[i] = b;
    // valid until the next rebuild (indices change only there), so the next step's kick_drift can place
    // the spheres of a body added between steps
    bodies_.index_[static_cast<size_t>(bodies_.start_[b]) + k] = i;
  }
  // the force of the first half kick: gravity alone (the caller inserts it free of contacts), as a free
  // flight from an earlier step would have it; the setup pass of the first step overwrites it
  bodies_.F_[b] = shape.mass * cfg_.gravity;
  if (ledger_started_) {  // inserted into a running system: its energy enters from outside
    const Vec3 I = shape.inertia, wb = bodies_.omega_body(b);
    ledger_.carried_in += 0.5 * shape.mass * dot(v, v) +
                          0.5 * (I.x * wb.x * wb.x + I.y * wb.y * wb.y + I.z * wb.z * wb.z) -
                          shape.mass * dot(cfg_.gravity, x);
  }
  return b;
}

void System::remove_particle(long long id) {
  for (size_t i = 0; i < p_.size(); ++i)
    if (p_.id[i] == id) return remove_particle_at(static_cast<int>(i));
  throw std::invalid_argument("remove_particle: no sphere with id " + std::to_string(id));
}

bool System::removal_pending(long long id) const {
  return std::find(pending_removal_.begin(), pending_removal_.end(), id) != pending_removal_.end();
}

double System::detach_contacts(int i) {
  // the pair slots and forces are those of the last force pass (indices change only at rebuilds)
  const bool listed = static_cast<size_t>(i) + 1 < csr_start_.size();  // else added since the last step
  if (!listed) return 0.0;
  double e = 0.0;
  for (int k = csr_start_[i]; k < csr_start_[i + 1]; ++k) {
    const int sl = csr_entry_[k] >> 1;
    const bool i_is_b = (csr_entry_[k] & 1) != 0;
    const int other = i_is_b ? pa_[sl] : pb_[sl];
    if (!ptouch_[sl] || removal_pending(p_.id[other])) continue;  // a pair of two leaving: booked once
    e += puel_[sl];
    // the partner's force and torque of the last step lose this contact, so that its next half kick is
    // that of the system without the leaving granule (as pass 2 sums it: a gets +F, Ta; b gets -F, Tb)
    const Vec3 f = i_is_b ? pF_[sl] : -pF_[sl];
    const Vec3 t = i_is_b ? pTa_[sl] : pTb_[sl];
    p_.force[other] -= f;
    p_.torque[other] -= t;
    const int bo = p_.body[other];
    if (bo >= 0) {
      const int k0 = bodies_.start_[bo] + static_cast<int>(p_.id[other] - bodies_.first_id_[bo]);
      const Vec3 r = rotate(bodies_.q_[bo], bodies_.offset_[k0]);
      bodies_.F_[bo] -= f;
      bodies_.T_[bo] -= cross(r, f) + t;
    }
  }
  for (int k = wstart_[i]; k < wstart_[i + 1]; ++k)
    if (wtouch_[k]) e += wuel_[k];
  return e;
}

void System::remove_particle_at(int i) {
  if (i < 0 || i >= static_cast<int>(p_.size())) throw std::invalid_argument("remove_particle_at: bad index");
  if (p_.body[i] >= 0)
    throw std::invalid_argument("remove_particle: spheres of rigid bodies cannot be removed (remove_body)");
  const long long id = p_.id[i];
  if (removal_pending(id)) return;
  if (ledger_started_) {
    // its energy as of the last step, and the elastic energy of its contacts
    const double e = 0.5 * p_.mass[i] * dot(p_.v[i], p_.v[i]) +
                     0.5 * p_.inertia[i] * dot(p_.omega[i], p_.omega[i]) -
                     p_.mass[i] * dot(cfg_.gravity, p_.x[i]);
    ledger_.carried_out += e + detach_contacts(i);
  }
  pending_removal_.push_back(id);
  need_rebuild_ = true;
}

void System::remove_body(int b) {
  if (b < 0 || b >= bodies_.size()) throw std::invalid_argument("remove_body: bad body index");
  const int k0 = bodies_.start_[b], k1 = bodies_.start_[b + 1];
  if (removal_pending(bodies_.first_id_[b])) return;
  if (ledger_started_) {
    // its energy as of the last step (as RigidBodies::finish sums it), and the elastic energy of the
    // contacts of its spheres
    const Vec3 I = bodies_.I_[b], wb = bodies_.wb_[b], v = bodies_.v_[b];
    double e = 0.5 * bodies_.mass_[b] * dot(v, v) +
               0.5 * (I.x * wb.x * wb.x + I.y * wb.y * wb.y + I.z * wb.z * wb.z) -
               bodies_.mass_[b] * dot(cfg_.gravity, bodies_.x_[b]);
    for (int k = k0; k < k1; ++k) e += detach_contacts(bodies_.index_[k]);
    ledger_.carried_out += e;
  }
  for (int k = k0; k < k1; ++k) pending_removal_.push_back(bodies_.first_id_[b] + (k - k0));
  need_rebuild_ = true;
}

double System::wall_torque(int w, Vec3 axis, Vec3 origin) const {
  const double n = norm(axis);
  if (!(n > 0)) throw std::invalid_argument("wall_torque: axis must be non-zero");
  const Vec3 m = wall_moment_.at(w) - cross(origin, wall_force_.at(w));
  return dot(m, axis) / n;
}

void System::fail(const std::string& cause, int particle, const std::string& contact,
                  const std::string& hint) const {
  Diagnosis d;
  d.step = step_;
  d.time_s = time_;
  if (particle >= 0 && particle < static_cast<int>(p_.size())) {
    d.granule_id = p_.id[particle];
    d.position_m = {p_.x[particle].x, p_.x[particle].y, p_.x[particle].z};
  }
  d.contact = contact;
  d.cause = cause;
  d.hint = hint;
  throw SimulationError(d);
}

// ---------------------------------------------------------------------------------------------------------
// Neighbor lists
// ---------------------------------------------------------------------------------------------------------
void System::rebuild() {
  ++rebuilds_;
  const Box& box = cfg_.box;
  // 1. Keys (ids) of the old live slots, taken before any index changes.
  // (old slots keep their old particle indices in pa_/pb_/wp_ until the swap below; old_id maps them to ids)
  const size_t nold = pa_.size();
  const size_t nwold = wp_.size();
  const std::vector<long long> old_id = p_.id;
  auto oka = [&](size_t s) { return old_id[pa_[s]]; };
  auto okb = [&](size_t s) { return old_id[pb_[s]]; };
  auto okw = [&](size_t s) { return old_id[wp_[s]]; };

  // 2. Compact: drop removed particles.
  if (!pending_removal_.empty()) {
    std::sort(pending_removal_.begin(), pending_removal_.end());
    std::vector<int> keep;
    keep.reserve(p_.size());
    for (size_t i = 0; i < p_.size(); ++i)
      if (!std::binary_search(pending_removal_.begin(), pending_removal_.end(), p_.id[i]))
        keep.push_back(static_cast<int>(i));
    // bodies leave whole (remove_body queues all their spheres): drop them, renumber the rest
    std::vector<uint8_t> body_gone(static_cast<size_t>(bodies_.size()), 0);
    bool bodies_leave = false;
    for (int b = 0; b < bodies_.size(); ++b)
      if (std::binary_search(pending_removal_.begin(), pending_removal_.end(), bodies_.first_sphere_id(b)))
        body_gone[b] = 1, bodies_leave = true;
    pending_removal_.clear();
    auto apply = [&](auto& v) { permute(v, keep); };
    apply(p_.id), apply(p_.material), apply(p_.radius), apply(p_.mass), apply(p_.inv_mass);
    apply(p_.inertia), apply(p_.inv_inertia), apply(p_.x), apply(p_.v), apply(p_.omega);
    apply(p_.force), apply(p_.torque), apply(p_.body), apply(p_.zone_force);
    if (bodies_leave) {
      std::vector<int> new_body;
      bodies_.remove(body_gone, new_body);
      for (int& b : p_.body)
        if (b >= 0) b = new_body[b];
    }
  }
  const int n = static_cast<int>(p_.size());

  // 3. Wrap periodic axes (keeping the potential energy continuous) and find the cell grid.
  double rmax = 0.0, rmin = std::numeric_limits<double>::max();
  for (int i = 0; i < n; ++i) rmax = std::max(rmax, p_.radius[i]), rmin = std::min(rmin, p_.radius[i]);
  if (cfg_.skin == 0.0 && n > 0) cfg_.skin = 0.2 * rmin;
  const double skin = cfg_.skin;
  const double cutoff = std::max(2.0 * rmax + skin, 1e-12);
  Vec3 lo = box.lo, ext = box.hi - box.lo;
  int nc[3];
  double cs[3];
  for (int k = 0; k < 3; ++k) {
    if (box.periodic[k]) {
      const double L = box.hi[k] - box.lo[k];
      for (int i = 0; i < n; ++i) {
        double& xi = p_.x[i][k];
        if (xi < box.lo[k] || xi >= box.hi[k]) {
          const double shift = std::floor((xi - box.lo[k]) / L) * L;
          xi -= shift;
          if (xi >= box.hi[k]) xi = box.lo[k];  // round-off guard
          if (p_.body[i] < 0) potential_offset_ -= p_.mass[i] * cfg_.gravity[k] * shift;
        }
      }
      nc[k] = static_cast<int>(std::floor(L / cutoff));
      if (nc[k] < 2)
        throw std::invalid_argument(
            "periodic box length " + std::to_string(L) +
            " m must be at least 2 * (2 R_max + skin) = " + std::to_string(2 * cutoff));
    } else {
      double mn = std::numeric_limits<double>::max(), mx = -mn;
      for (int i = 0; i < n; ++i) mn = std::min(mn, p_.x[i][k]), mx = std::max(mx, p_.x[i][k]);
      if (n == 0) mn = mx = 0.0;
      lo[k] = mn;
      ext[k] = std::max(mx - mn, cutoff);
      nc[k] = std::max(1, std::min(static_cast<int>(std::floor(ext[k] / cutoff)), 1 << 20));
    }
    cs[k] = ext[k] / nc[k];
  }
  const long long ncell = 1LL * nc[0] * nc[1] * nc[2];
  if (ncell > 64LL * n + 1000000) {  // sparse domain: coarsen z-first to keep the grid O(N)
    // fall back to fewer cells along the non-periodic axes
    for (int k = 2; k >= 0 && 1LL * nc[0] * nc[1] * nc[2] > 64LL * n + 1000000; --k)
      if (!box.periodic[k]) {
        nc[k] = std::max(1, static_cast<int>(nc[k] / 8));
        cs[k] = ext[k] / nc[k];
      }
  }
  const int ncells = nc[0] * nc[1] * nc[2];
  auto cell_coord = [&](const Vec3& x, int k) {
    int c = static_cast<int>(std::floor((x[k] - lo[k]) / cs[k]));
    return std::clamp(c, 0, nc[k] - 1);
  };

  // 4. Spatial sort: counting sort by cell (stable, so deterministic).
  // memory locality: the axis with the fewest cells varies fastest in the cell index (a flat bed is
  // ordered column by column, so the neighbours above and below are close in memory)
  int ax[3] = {0, 1, 2};
  std::sort(ax, ax + 3, [&](int p, int q) { return nc[p] < nc[q] || (nc[p] == nc[q] && p < q); });
  auto cell_index = [&](const int* c3) {
    return (c3[ax[2]] * nc[ax[1]] + c3[ax[1]]) * nc[ax[0]] + c3[ax[0]];
  };
  csr_entry_.clear(), csr_entry_.shrink_to_fit();  // rebuilt at the end; frees memory for the peak
  std::vector<int> cell_of(n), cell_start(ncells + 1, 0);
  for (int i = 0; i < n; ++i) {
    const Vec3& x = p_.x[i];
    const int c3[3] = {cell_coord(x, 0), cell_coord(x, 1), cell_coord(x, 2)};
    cell_of[i] = cell_index(c3);
    ++cell_start[cell_of[i] + 1];
  }
  for (int c = 0; c < ncells; ++c) cell_start[c + 1] += cell_start[c];
  {
    std::vector<int> order(n), fill(cell_start.begin(), cell_start.end() - 1);
    for (int i = 0; i < n; ++i) order[fill[cell_of[i]]++] = i;
    auto apply = [&](auto& v) { permute(v, order); };
    apply(p_.id), apply(p_.material), apply(p_.radius), apply(p_.mass), apply(p_.inv_mass);
    apply(p_.inertia), apply(p_.inv_inertia), apply(p_.x), apply(p_.v), apply(p_.omega);
    apply(p_.force), apply(p_.torque), apply(p_.body), apply(p_.zone_force), apply(cell_of);
  }
  x0_ = p_.x;

  // 5. Pair list: full 27-cell stencil, keep j > i, count - scan - fill.
  const Vec3* X = p_.x.data();
  const double* R = p_.radius.data();
  const int* BD = p_.body.data();
  std::vector<int> count(n + 1, 0);
  auto visit = [&](int i, auto&& emit) {
    int c3[3];
    {
      const int c = cell_of[i];
      c3[ax[0]] = c % nc[ax[0]];
      c3[ax[1]] = (c / nc[ax[0]]) % nc[ax[1]];
      c3[ax[2]] = c / (nc[ax[0]] * nc[ax[1]]);
    }
    const int cx = c3[0], cy = c3[1], cz = c3[2];
    for (int oz = -1; oz <= 1; ++oz)
      for (int oy = -1; oy <= 1; ++oy)
        for (int ox = -1; ox <= 1; ++ox) {
          int q[3] = {cx + ox, cy + oy, cz + oz};
          int s[3] = {0, 0, 0};
          bool skip = false;
          for (int k = 0; k < 3; ++k) {
            if (q[k] < 0 || q[k] >= nc[k]) {
              if (!box.periodic[k]) {
                skip = true;
                break;
              }
              s[k] = q[k] < 0 ? -1 : 1;
              q[k] -= s[k] * nc[k];
            }
          }
          if (skip) continue;
          // with 2 cells along an axis, offsets -1 and +1 reach the same cell through different images
          const uint8_t code = static_cast<uint8_t>((s[0] + 1) * 9 + (s[1] + 1) * 3 + (s[2] + 1));
          const Vec3 sh = shifts_[code];
          const int qc = cell_index(q);
          for (int j = cell_start[qc]; j < cell_start[qc + 1]; ++j) {
            if (j <= i || (BD[i] >= 0 && BD[i] == BD[j])) continue;  // no contacts inside a body
            const Vec3 d = X[i] - X[j] - sh;
            const double rc = R[i] + R[j] + skin;
            if (dot(d, d) < rc * rc) emit(j, code);
          }
        }
  };
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    int c = 0;
    visit(i, [&](int, uint8_t) { ++c; });
    count[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];
  const size_t ns = static_cast<size_t>(count[n]);
  std::vector<int> na(ns), nb(ns);
  std::vector<uint8_t> nshift(ns);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    int k = count[i];
    visit(i, [&](int j, uint8_t code) {
      if (p_.id[i] < p_.id[j]) {
        na[k] = i, nb[k] = j, nshift[k] = code;
      } else {
        na[k] = j, nb[k] = i, nshift[k] = static_cast<uint8_t>(26 - code);
      }
      ++k;
    });
  }

  std::vector<int>().swap(cell_of);
  std::vector<int>().swap(cell_start);
  std::vector<int>().swap(count);

  // 6. Map the pair history by key (lower id, higher id).
  long long maxid = 0;
  for (int i = 0; i < n; ++i) maxid = std::max(maxid, p_.id[i]);
  for (long long id : old_id) maxid = std::max(maxid, id);
  std::vector<int> idx_start(static_cast<size_t>(maxid + 2), 0), idx_slot;
  auto build_index = [&](size_t nslots, auto&& live, auto&& key) {
    std::fill(idx_start.begin(), idx_start.end(), 0);
    for (size_t s = 0; s < nslots; ++s)
      if (live(s)) ++idx_start[key(s) + 1];
    for (size_t k = 0; k + 1 < idx_start.size(); ++k) idx_start[k + 1] += idx_start[k];
    idx_slot.assign(static_cast<size_t>(idx_start.back()), 0);
    std::vector<int> fill(idx_start.begin(), idx_start.end() - 1);
    for (size_t s = 0; s < nslots; ++s)
      if (live(s)) idx_slot[fill[key(s)]++] = static_cast<int>(s);
  };
  {
    // field at a time (old array freed right after its new one is filled) to keep the peak memory low
    auto live = [&](size_t s) { return ptouch_[s] != 0 || pdiss_[s] != 0.0; };
    build_index(nold, live, oka);
    std::vector<uint8_t> matched(nold, 0);
    std::vector<int> src(ns, -1);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (size_t s = 0; s < ns; ++s) {
      const long long ka = p_.id[na[s]], kb = p_.id[nb[s]];
      for (int e = idx_start[ka]; e < idx_start[ka + 1]; ++e) {
        const int o = idx_slot[e];
        if (okb(o) != kb) continue;
        matched[o] = 1;
        src[s] = o;
        break;
      }
    }
    for (size_t o = 0; o < nold; ++o)
      if (live(o) && !matched[o] && pdiss_[o] != 0.0) {
        ContactRecord r;
        r.id_a = oka(o), r.id_b = okb(o), r.dissipated = pdiss_[o], r.ended = true;
        retired_.push_back(r);
      }
    std::vector<uint8_t>().swap(matched);
    auto remap = [&](auto& v) {
      using T = typename std::decay_t<decltype(v)>::value_type;
      std::vector<T> out(ns, T{});
      if (!v.empty())
        for (size_t k = 0; k < ns; ++k)
          if (src[k] >= 0) out[k] = v[src[k]];
      v.swap(out);
    };
    remap(ptouch_), remap(pshear_), remap(pF_), remap(pTa_), remap(pTb_);
    if (cfg_.model.rolling == RollingModel::epsd) remap(proll_);  // CDT keeps no rolling state
    remap(pun_), remap(puel_), remap(pdiss_);
    if (cfg_.model.normal == NormalLaw::hysteretic) remap(pdmax_);
    pa_.swap(na), pb_.swap(nb), pshift_.swap(nshift);
    std::vector<int>().swap(na);
    std::vector<int>().swap(nb);
    std::vector<uint8_t>().swap(nshift);
  }

  // 7. Wall lists: particles closer than R + skin to each wall, sorted by particle.
  const int nw = num_walls();
  auto wall_distance = [&](int w, const Vec3& x) {
    const Wall& W = walls_[w];
    const Vec3 rel = x - W.point;
    if (W.shape == Wall::Shape::plane) return plane_distance(W, x);
    if (W.shape == Wall::Shape::screw_partner) return std::numeric_limits<double>::infinity();
    const Vec3 rad = rel - dot(rel, W.normal) * W.normal;
    const double rho = norm(rad);
    return W.shape == Wall::Shape::cylinder_inside ? W.radius - rho : rho - W.radius;
  };
  // screw and barrel: one slot per candidate (surface, occurrence), after the plane/cylinder slots
  const double phi = screw_angle();
  std::vector<int> wcount(n + 1, 0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    int c = 0;
    for (int w = 0; w < nw; ++w) c += wall_distance(w, p_.x[i]) < p_.radius[i] + skin;
    if (screw_) {
      ScrewCandidates sc;
      screw_candidates(*screw_, p_.x[i], p_.radius[i], phi, skin, sc);
      c += sc.n;
    }
    wcount[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) wcount[i + 1] += wcount[i];
  const size_t nws = static_cast<size_t>(wcount[n]);
  std::vector<int> nwp(nws), nww(nws);
  std::vector<uint8_t> nwsurf(nws, kNoSurface), nwocc(nws, 0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
  for (int i = 0; i < n; ++i) {
    int k = wcount[i];
    for (int w = 0; w < nw; ++w)
      if (wall_distance(w, p_.x[i]) < p_.radius[i] + skin) nwp[k] = i, nww[k] = w, ++k;
    if (screw_) {
      ScrewCandidates sc;
      screw_candidates(*screw_, p_.x[i], p_.radius[i], phi, skin, sc);
      for (int c = 0; c < sc.n; ++c, ++k) {
        nwp[k] = i, nww[k] = screw_wall_of_surface_[sc.surf[c]];
        nwsurf[k] = sc.surf[c], nwocc[k] = sc.occ[c];
      }
    }
  }
  screw_phi_at_rebuild_ = phi;
  {
    auto live = [&](size_t s) { return wtouch_[s] != 0 || wdiss_[s] != 0.0; };
    build_index(nwold, live, okw);
    std::vector<uint8_t> matched(nwold, 0), t(nws, 0);
    std::vector<Vec3> sh(nws), ro(nws), F(nws), T(nws), tq(nws);
    std::vector<double> dm(nws, 0.0), un(nws, 0.0), uel(nws, 0.0), di(nws, 0.0), dl(nws, 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin)
    for (size_t s = 0; s < nws; ++s) {
      const long long k = p_.id[nwp[s]];
      for (int e = idx_start[k]; e < idx_start[k + 1]; ++e) {
        const int o = idx_slot[e];
        if (ww_[o] != nww[s] || wsurf_[o] != nwsurf[s] || wocc_[o] != nwocc[s]) continue;
        matched[o] = 1;
        t[s] = wtouch_[o], sh[s] = wshear_[o], ro[s] = wroll_[o], F[s] = wF_[o], T[s] = wT_[o];
        tq[s] = wtq_[o], dm[s] = wdmax_[o], un[s] = wun_[o], uel[s] = wuel_[o], di[s] = wdiss_[o];
        dl[s] = wdelta_[o];
        break;
      }
    }
    for (size_t o = 0; o < nwold; ++o)
      if (live(o) && !matched[o] && wdiss_[o] != 0.0) {
        ContactRecord r;
        r.id_a = okw(o), r.wall = ww_[o], r.dissipated = wdiss_[o], r.ended = true;
        retired_.push_back(r);
      }
    wp_.swap(nwp), ww_.swap(nww), wtouch_.swap(t), wshear_.swap(sh), wroll_.swap(ro), wF_.swap(F);
    wT_.swap(T), wtq_.swap(tq), wdmax_.swap(dm), wun_.swap(un), wuel_.swap(uel), wdiss_.swap(di);
    wdelta_.swap(dl);
    wsurf_.swap(nwsurf), wocc_.swap(nwocc);
  }
  wstart_.swap(wcount);

  // 8. CSR index of pair slots per particle (entry = slot*2 + side), filled in slot order.
  csr_start_.assign(n + 1, 0);
  for (size_t s = 0; s < ns; ++s) ++csr_start_[pa_[s] + 1], ++csr_start_[pb_[s] + 1];
  for (int i = 0; i < n; ++i) csr_start_[i + 1] += csr_start_[i];
  csr_entry_.assign(2 * ns, 0);
  {
    std::vector<int> fill(csr_start_.begin(), csr_start_.end() - 1);
    for (size_t s = 0; s < ns; ++s) {
      csr_entry_[fill[pa_[s]]++] = static_cast<int>(2 * s);
      csr_entry_[fill[pb_[s]]++] = static_cast<int>(2 * s + 1);
    }
  }
  for (int w = 0; w < nw; ++w) wall_point_at_rebuild_[w] = walls_[w].point;
  if (!bodies_.empty()) bodies_.reindex(p_);
  need_rebuild_ = false;
}

// ---------------------------------------------------------------------------------------------------------
// Forces (pass 1: per contact slot; pass 2: per particle gather + second half kick) and the ledger
// ---------------------------------------------------------------------------------------------------------
template <NormalLaw NL, TangentialStiffness TS, RollingModel RM>
void System::compute_forces_t() {
  using Law = ContactLaw<NL, TS, RM>;
  const bool setup = !ledger_started_;
  const int nw = num_walls();
  AccLayout L{1 + nw, nw};
  const int nt = omp_get_max_threads();
  std::vector<double> acc(static_cast<size_t>(nt * L.stride()), 0.0);
  std::vector<Failure> failures(static_cast<size_t>(nt));
  std::vector<LargeOverlaps> large(static_cast<size_t>(nt));
  const double warn = kLargeOverlapFraction;
  const double watch = std::min(warn, cfg_.max_overlap_fraction);  // below it neither counts nor fails
  const double dt = cfg_.dt;
  const double half = setup ? 0.0 : 0.5 * dt;  // setup: forces of the initial state, no kick, no history
  const double tdt = setup ? 0.0 : dt;         // history increment time
  const double kappa = cfg_.model.kappa;
  const double ovl = cfg_.max_overlap_fraction;
  const int nm = mats_.size();
  const Vec3 g = cfg_.gravity;
  const int n = static_cast<int>(p_.size());
  const size_t ns = pa_.size(), nws = wp_.size();

  const Vec3* __restrict X = p_.x.data();
  Vec3* __restrict V = p_.v.data();
  Vec3* __restrict W = p_.omega.data();
  const double* __restrict R = p_.radius.data();
  const double* __restrict M = p_.mass.data();
  const double* __restrict IM = p_.inv_mass.data();
  const double* __restrict II = p_.inv_inertia.data();
  const double* __restrict IN = p_.inertia.data();
  const int* __restrict MAT = p_.material.data();
  const int* __restrict BD = p_.body.data();
  const PairConst* __restrict PC = pconst_.data();

  // slot arrays as local restrict pointers (stores to the uint8 flags would otherwise force reloads)
  const int* __restrict lpa_ = pa_.data();
  const int* __restrict lpb_ = pb_.data();
  const uint8_t* __restrict lpshift_ = pshift_.data();
  uint8_t* __restrict lptouch_ = ptouch_.data();
  Vec3* __restrict lpshear_ = pshear_.data();
  Vec3* __restrict lproll_ = proll_.data();
  Vec3* __restrict lpF_ = pF_.data();
  Vec3* __restrict lpTa_ = pTa_.data();
  Vec3* __restrict lpTb_ = pTb_.data();
  double* __restrict lpdmax_ = pdmax_.data();
  double* __restrict lpun_ = pun_.data();
  double* __restrict lpuel_ = puel_.data();
  double* __restrict lpdiss_ = pdiss_.data();
  const Vec3* __restrict SH = shifts_.data();
  // previous rolling torque on a: EPSD stores it; CDT recovers it from the stored torques,
  // T_a = -c_a t + M, T_b = -c_b t - M  =>  M = (c_b T_a - c_a T_b)/(c_a + c_b), with this step's lever
  // arms (exact total dissipation; only the rolling/slip split carries an O(dt) error for CDT)
  auto prev_roll = [&](size_t s, double ca, double cb) -> Vec3 {
    if constexpr (RM == RollingModel::epsd) return lproll_[s];
    if constexpr (RM == RollingModel::cdt) return (1.0 / (ca + cb)) * (cb * lpTa_[s] - ca * lpTb_[s]);
    return Vec3{};
  };

  const Vec3* __restrict gpF_ = pF_.data();
  const Vec3* __restrict gpTa_ = pTa_.data();
  const Vec3* __restrict gpTb_ = pTb_.data();
  const int* __restrict gcsr_start_ = csr_start_.data();
  const int* __restrict gcsr_entry_ = csr_entry_.data();
  const int* __restrict gwstart_ = wstart_.data();
  const Vec3* __restrict gwF_ = wF_.data();
  const Vec3* __restrict gwT_ = wT_.data();
  const uint8_t* __restrict WSF = wsurf_.data();
  const uint8_t* __restrict WOC = wocc_.data();
  const double phi = screw_angle();
  std::vector<long long> missed(static_cast<size_t>(nt), 0);
  Vec3* __restrict FO = p_.force.data();
  Vec3* __restrict TO = p_.torque.data();
  // outlet zone: the free spheres in it, and the rigid bodies whose centre of mass lies in it, share force_z
  // by mass (serial sums: the same bits for any thread count)
  const bool zone_on = zone_.enabled();
  const double zb = zone_.z_begin, ze = zone_.z_end;
  double zone_mass = 0.0;
  zone_count_ = 0;
  if (zone_on) {
    for (int p = 0; p < n; ++p)
      if (BD[p] < 0 && X[p].z >= zb && X[p].z < ze) zone_mass += M[p], ++zone_count_;
    for (int b = 0; b < bodies_.size(); ++b)
      if (bodies_.x_[b].z >= zb && bodies_.x_[b].z < ze) zone_mass += bodies_.mass_[b], ++zone_count_;
  }
  const double zone_accel =
      zone_mass > 0.0 ? zone_.force_z / std::max(zone_mass, zone_.mass_full) : 0.0;  // [N/kg]
  zone_mass_ = zone_mass;
  const double zone_dir = zone_.force_z < 0.0 ? -1.0 : 1.0;
  const double inv_release = zone_.release_speed > 0.0 ? 1.0 / zone_.release_speed : 0.0;
  double* __restrict ZF = p_.zone_force.data();
  // bodies: the axial force at the centre of mass (no torque), kept on the body's first sphere's zone_force
  // (RigidBodies::finish adds it to the body's force); its work as for a free sphere, with the body's
  // mid-step velocity
  double body_zone_force = 0.0, body_zone_work = 0.0;
  if (zone_on)
    for (int b = 0; b < bodies_.size(); ++b) {
      const int first = bodies_.index_[static_cast<size_t>(bodies_.start_[b])];
      double fz = 0.0;
      const double vz = bodies_.v_[b].z;
      if (bodies_.x_[b].z >= zb && bodies_.x_[b].z < ze) {
        const double with = zone_dir * vz;
        const double sc = (inv_release > 0.0 && with > 0.0) ? std::max(0.0, 1.0 - with * inv_release) : 1.0;
        fz = sc * zone_accel * bodies_.mass_[b];
        body_zone_force += fz;
      }
      if (!setup) body_zone_work += 0.5 * dt * (ZF[first] + fz) * vz;
      ZF[first] = fz;
    }

#pragma omp parallel if (n > kParallelMin)
  {
    const int t = omp_get_thread_num(), T = omp_get_num_threads();
    double* __restrict A = acc.data() + static_cast<size_t>(t) * L.stride();
    Failure& fl = failures[t];
    LargeOverlaps& lo = large[t];
    ContactState st;
    WallContacts wc;
    // ---- pass 1a: granule-granule slots
    const size_t s0 = ns * t / T, s1 = ns * (t + 1) / T;
    // register accumulators, stored into this thread's block after the loop
    double acc_n = 0.0, acc_slip = 0.0, acc_roll = 0.0, acc_damp = 0.0, acc_el = 0.0, acc_touch = 0.0;
    for (size_t s = s0; s < s1; ++s) {
      const int a = lpa_[s], b = lpb_[s];
      Vec3 d = X[a] - X[b];
      if (lpshift_[s] != kNoShift) d -= SH[lpshift_[s]];
      const double r2 = dot(d, d);
      const double rs = R[a] + R[b];
      if (r2 >= rs * rs) {
        if (!lptouch_[s]) continue;
        // separation: last trapezoid half of the work, then forget the history (keep the dissipation)
        const Vec3 en = (1.0 / std::sqrt(r2)) * d;
        const Vec3 vr = V[a] - V[b], wrel = W[a] - W[b];
        const Vec3 Fp = lpF_[s];
        const double Wt = 0.5 * dt * (dot(Fp, vr) + dot(lpTa_[s], W[a]) + dot(lpTb_[s], W[b]));
        const double Wn = 0.5 * dt * dot(Fp, en) * dot(vr, en);
        const double Wr = 0.5 * dt * dot(prev_roll(s, R[a], R[b]), wrel);
        const double Dn = -Wn + lpun_[s], Dr = -Wr, Dtg = -(Wt - Wn - Wr) + (lpuel_[s] - lpun_[s]);
        if (!setup) {
          acc_n += Dn;
          acc_slip += Dtg;
          acc_roll += Dr;
          lpdiss_[s] += Dn + Dtg + Dr;
        }
        lptouch_[s] = 0, lpshear_[s] = {}, lpF_[s] = {}, lpTa_[s] = {}, lpTb_[s] = {};
        if constexpr (RM == RollingModel::epsd) lproll_[s] = {};
        lpun_[s] = 0.0, lpuel_[s] = 0.0;
        if constexpr (NL == NormalLaw::hysteretic) lpdmax_[s] = 0.0;
        continue;
      }
      const double r = std::sqrt(r2);
      const Vec3 en = (1.0 / r) * d;
      const double delta = rs - r;
      if (delta > watch * std::min(R[a], R[b])) {  // rare: the branch costs nothing in the common case
        const double rmin = std::min(R[a], R[b]);
        if (delta > warn * rmin)
          lo.max_fraction = std::max(lo.max_fraction, delta / rmin), ++lo.contact_steps;
        if (delta > ovl * rmin && fl.kind == 0) fl = {1, a, b, delta};
      }
      const PairConst& pc = PC[MAT[a] * nm + MAT[b]];
      st.shear = lpshear_[s];
      if constexpr (RM == RollingModel::epsd) st.roll = lproll_[s];
      st.dmax = NL == NormalLaw::hysteretic ? lpdmax_[s] : 0.0;
      ContactIn in;
      in.en = en, in.delta = delta, in.vr = V[a] - V[b];
      in.cri = R[a] - 0.5 * delta, in.crj = R[b] - 0.5 * delta;
      in.wa = W[a], in.wb = W[b];
      in.rstar = R[a] * R[b] / rs;
      in.mstar = M[a] * M[b] / (M[a] + M[b]);
      in.inv_i = II[a] + II[b];
      const ContactOut o = Law::eval(in, pc.estar, pc.gstar, pc.beta, pc.ct, pc.mu, pc.mur, pc.ky, pc.inv_e2,
                                     kappa, tdt, dt, st);
      const Vec3 tq = cross(en, o.ft);
      const Vec3 F = o.fn * en + o.ft;
      const Vec3 Ta = -in.cri * tq + o.mroll, Tb = -in.crj * tq - o.mroll;
      if (!setup) {
        // ledger: trapezoid work of this contact on its partners, minus the change of stored energy
        const Vec3 wrel = in.wa - in.wb;
        const double vn = dot(in.vr, en);
        const double Wt =
            0.5 * dt * (dot(lpF_[s] + F, in.vr) + dot(lpTa_[s] + Ta, in.wa) + dot(lpTb_[s] + Tb, in.wb));
        const double Wn = 0.5 * dt * (dot(lpF_[s], en) + o.fn) * vn;
        const double Wr = 0.5 * dt * dot(prev_roll(s, in.cri, in.crj) + o.mroll, wrel);
        const double uel = o.un + o.ut + o.ur;
        const double ur_old = o.ur_old;
        const double Dn = -Wn - (o.un - lpun_[s]);
        const double Dr = -Wr - (o.ur - ur_old);
        const double Dtg = -(Wt - Wn - Wr) - ((o.ut) - (lpuel_[s] - lpun_[s] - ur_old));
        acc_n += Dn;
        acc_damp += o.tangential_damping;
        acc_slip += Dtg - o.tangential_damping;
        acc_roll += Dr;
        lpdiss_[s] += Dn + Dtg + Dr;
        acc_el += uel;
        lpuel_[s] = uel;
      } else {
        lpuel_[s] = o.un + o.ut + o.ur;
        acc_el += lpuel_[s];
      }
      lpun_[s] = o.un;
      acc_touch += 1.0;
      lpshear_[s] = st.shear;
      if constexpr (RM == RollingModel::epsd) lproll_[s] = o.mroll;
      if constexpr (NL == NormalLaw::hysteretic) lpdmax_[s] = st.dmax;
      lpF_[s] = F, lpTa_[s] = Ta, lpTb_[s] = Tb, lptouch_[s] = 1;
    }
    A[L.diss(0, Law::kNormalMechanism)] += acc_n;
    A[L.diss(0, kTangentialSlip)] += acc_slip;
    A[L.diss(0, kRolling)] += acc_roll;
    A[L.diss(0, kDamping)] += acc_damp;
    A[L.elastic()] += acc_el;
    A[L.touching()] += acc_touch;
    // ---- pass 1b: granule-wall slots
    const size_t w0 = nws * t / T, w1 = nws * (t + 1) / T;
    int queried = -1;  // particle whose screw/barrel query is in wc (slots are sorted by particle)
    for (size_t s = w0; s < w1; ++s) {
      const int p = wp_[s], w = ww_[s];
      const Wall& WL = walls_[w];
      const Vec3 rel = X[p] - WL.point;
      double dist;
      Vec3 en;
      if (WSF[s] != kNoSurface) {
        // screw/barrel slot: one exact query per particle at the current screw angle (within the skin, so a
        // separating contact still finds its surface and normal)
        if (p != queried) {
          wc.clear();
          screw_->query(to_eigen(X[p]), R[p], phi, wc, cfg_.skin);
          queried = p;
          // the first screw slot of p checks that every touching result has a slot
          if (s == static_cast<size_t>(gwstart_[p]) || WSF[s - 1] == kNoSurface) {
            std::array<uint8_t, kSurfaceCount> seen{};
            for (int k = 0; k < wc.size; ++k) {
              const uint8_t sf = static_cast<uint8_t>(wc.items[k].surface), oc = seen[sf]++;
              if (!(wc.items[k].gap < 0.0)) continue;
              bool has = false;
              for (int e = static_cast<int>(s); e < gwstart_[p + 1] && !has; ++e)
                has = WSF[e] == sf && WOC[e] == oc;
              if (!has) ++missed[t];
            }
          }
        }
        const int k = find_surface(wc, WSF[s], WOC[s]);
        if (k >= 0) {
          dist = wc.items[k].distance;
          en = from_eigen(wc.items[k].normal);
        } else {  // left the skin or the surface's region: separated; normal of the last force
          dist = std::numeric_limits<double>::infinity();
          const double fm = norm(wF_[s]);
          en = fm > 0 ? (1.0 / fm) * wF_[s] : Vec3{0, 0, 1};
        }
      } else if (WL.shape == Wall::Shape::plane) {
        dist = plane_distance(WL, X[p]);
        en = WL.normal;
      } else {
        const Vec3 rad = rel - dot(rel, WL.normal) * WL.normal;
        const double rho = norm(rad);
        const double sg = WL.shape == Wall::Shape::cylinder_inside ? -1.0 : 1.0;
        dist = sg * (rho - WL.radius);
        en = (sg / std::max(rho, 1e-300)) * rad;
      }
      const double delta = std::isfinite(dist) ? R[p] - dist : -1.0;
      const int cls = 1 + w;
      if (delta <= 0.0) {
        if (!wtouch_[s]) continue;
        const Vec3 c = X[p] - R[p] * en;
        const Vec3 vw = WL.velocity + cross(WL.omega, c - WL.point);
        const Vec3 Fp = wF_[s];
        const Vec3 vr = V[p] - vw, wrel = W[p] - WL.omega;
        const double Wp = 0.5 * dt * (dot(Fp, V[p]) + dot(wT_[s], W[p]));
        const double Wd = 0.5 * dt * (dot(Fp, vw) + dot(wroll_[s], WL.omega));
        const double Wn = 0.5 * dt * dot(Fp, en) * dot(vr, en);
        const double Wr = 0.5 * dt * dot(wroll_[s], wrel);
        const double Dn = -Wn + wun_[s], Dr = -Wr, Dtg = -((Wp - Wd) - Wn - Wr) + (wuel_[s] - wun_[s]);
        if (!setup) {
          A[L.diss(cls, Law::kNormalMechanism)] += Dn;
          A[L.diss(cls, kTangentialSlip)] += Dtg;
          A[L.diss(cls, kRolling)] += Dr;
          A[L.drive(w)] += Wd;
          wdiss_[s] += Dn + Dtg + Dr;
        }
        wtouch_[s] = 0, wshear_[s] = {}, wroll_[s] = {}, wF_[s] = {}, wT_[s] = {}, wtq_[s] = {};
        wdmax_[s] = 0.0, wun_[s] = 0.0, wuel_[s] = 0.0, wdelta_[s] = 0.0;
        continue;
      }
      if (delta > watch * R[p]) {
        if (delta > warn * R[p])
          lo.max_fraction = std::max(lo.max_fraction, delta / R[p]), ++lo.contact_steps;
        if (delta > ovl * R[p] && fl.kind == 0) fl = {2, p, w, delta};
      }
      const PairConst& pc = PC[MAT[p] * nm + WL.material];
      ContactIn in;
      in.en = en, in.delta = delta;
      in.cri = R[p] - 0.5 * delta, in.crj = 0.0;
      const Vec3 c = X[p] - in.cri * en;
      const Vec3 vw = WL.velocity + cross(WL.omega, c - WL.point);
      in.vr = V[p] - vw;
      in.wa = W[p], in.wb = WL.omega;
      in.rstar = R[p];
      in.mstar = M[p];
      in.inv_i = II[p];
      st.shear = wshear_[s], st.roll = wroll_[s], st.dmax = wdmax_[s];
      const ContactOut o = Law::eval(in, pc.estar, pc.gstar, pc.beta, pc.ct, pc.mu, pc.mur, pc.ky, pc.inv_e2,
                                     kappa, tdt, dt, st);
      const Vec3 F = o.fn * en + o.ft;
      const Vec3 Tp = -in.cri * cross(en, o.ft) + o.mroll;
      const Vec3 tq = cross(c, -F) - o.mroll;
      if (!setup) {
        const Vec3 wrel = in.wa - in.wb;
        const double Wp = 0.5 * dt * (dot(wF_[s] + F, V[p]) + dot(wT_[s] + Tp, W[p]));
        const double Wd = 0.5 * dt * (dot(wF_[s] + F, vw) + dot(wroll_[s] + o.mroll, WL.omega));
        const double Wn = 0.5 * dt * (dot(wF_[s], en) + o.fn) * dot(in.vr, en);
        const double Wr = 0.5 * dt * dot(wroll_[s] + o.mroll, wrel);
        const double uel = o.un + o.ut + o.ur;
        const double Dn = -Wn - (o.un - wun_[s]);
        const double Dr = -Wr - (o.ur - o.ur_old);
        const double Dtg = -((Wp - Wd) - Wn - Wr) - (o.ut - (wuel_[s] - wun_[s] - o.ur_old));
        A[L.diss(cls, Law::kNormalMechanism)] += Dn;
        A[L.diss(cls, kDamping)] += o.tangential_damping;
        A[L.diss(cls, kTangentialSlip)] += Dtg - o.tangential_damping;
        A[L.diss(cls, kRolling)] += Dr;
        A[L.drive(w)] += Wd;
        wdiss_[s] += Dn + Dtg + Dr;
        wuel_[s] = uel;
      } else {
        wuel_[s] = o.un + o.ut + o.ur;
      }
      A[L.elastic()] += wuel_[s];
      wun_[s] = o.un;
      wshear_[s] = st.shear, wroll_[s] = o.mroll, wdmax_[s] = st.dmax;
      wF_[s] = F, wT_[s] = Tp, wtq_[s] = tq, wtouch_[s] = 1, wdelta_[s] = delta;
    }
#pragma omp barrier
    // ---- pass 2: gather per particle in a fixed order, second half kick, energies
    const int p0 = static_cast<int>(1LL * n * t / T), p1 = static_cast<int>(1LL * n * (t + 1) / T);
    for (int p = p0; p < p1; ++p) {
      Vec3 F = BD[p] < 0 ? M[p] * g : Vec3{}, Tq{};
      for (int e = gcsr_start_[p]; e < gcsr_start_[p + 1]; ++e) {
        const int code = gcsr_entry_[e];
        const int s = code >> 1;
        if (code & 1) {
          F -= gpF_[s];
          Tq += gpTb_[s];
        } else {
          F += gpF_[s];
          Tq += gpTa_[s];
        }
      }
      for (int e = gwstart_[p]; e < gwstart_[p + 1]; ++e) {
        F += gwF_[e];
        Tq += gwT_[e];
      }
      if (zone_on && BD[p] < 0) {
        double fz = 0.0;
        if (X[p].z >= zb && X[p].z < ze) {
          // moving with the force (upstream) at v: scaled by 1 - v / release_speed
          const double with = zone_dir * V[p].z;
          const double sc = (inv_release > 0.0 && with > 0.0) ? std::max(0.0, 1.0 - with * inv_release) : 1.0;
          fz = sc * zone_accel * M[p];
          A[L.zone_force()] += fz;
        }
        // trapezoid work over the step, as for the contacts: 1/2 (f_n + f_n+1) v_n+1/2 dt
        if (!setup) A[L.zone_work()] += 0.5 * dt * (ZF[p] + fz) * V[p].z;
        ZF[p] = fz;
        F.z += fz;
      }
      FO[p] = F;
      TO[p] = Tq;
      if (BD[p] >= 0) continue;  // body sphere: RigidBodies::finish kicks the body
      Vec3 v = V[p] + (half * IM[p]) * F;
      Vec3 w = W[p] + (half * II[p]) * Tq;
      V[p] = v;
      W[p] = w;
      A[L.kinetic()] += 0.5 * M[p] * dot(v, v);
      A[L.rotational()] += 0.5 * IN[p] * dot(w, w);
      A[L.potential()] -= M[p] * dot(g, X[p]);
      if (!std::isfinite(v.x + v.y + v.z + w.x + w.y + w.z) && fl.kind == 0) fl = {3, p, -1, 0.0};
    }
  }

  if (!setup)
    for (const LargeOverlaps& l : large) {
      large_overlap_max_ = std::max(large_overlap_max_, l.max_fraction);
      large_overlap_steps_ += l.contact_steps;
    }
  // failures: first thread in order (deterministic for a given thread count)
  for (const Failure& f : failures) {
    if (f.kind == 0) continue;
    const double dtinfo = cfg_.dt;
    if (f.kind == 1)
      fail("overlap " +
               std::to_string(100.0 * f.value / std::min(p_.radius[f.particle], p_.radius[f.other])) +
               " % of the radius",
           f.particle,
           "granule " + std::to_string(p_.id[f.particle]) + " - granule " + std::to_string(p_.id[f.other]),
           "time step too large for the contact stiffness or impact speed (dt = " + std::to_string(dtinfo) +
               " s; reduce it), or granules inserted overlapping");
    if (f.kind == 2)
      fail("overlap " + std::to_string(100.0 * f.value / p_.radius[f.particle]) + " % of the radius",
           f.particle, "granule " + std::to_string(p_.id[f.particle]) + " - wall " + walls_[f.other].name,
           "wall moving too fast or servo gain too high, or time step too large (dt = " +
               std::to_string(dtinfo) + " s)");
    fail("NaN or infinite velocity", f.particle, "",
         "time step too large (dt = " + std::to_string(dtinfo) +
             " s; use <= 0.2 x Rayleigh time) or invalid material/contact parameters");
  }

  for (long long m : missed)
    if (m > 0) screw_missed_ += m, need_rebuild_ = true;

  // deterministic reductions: thread order
  std::vector<double> sum(static_cast<size_t>(L.stride()), 0.0);
  for (int t = 0; t < nt; ++t)
    for (int k = 0; k < L.stride(); ++k) sum[k] += acc[static_cast<size_t>(t) * L.stride() + k];
  for (int c = 0; c < L.ncls; ++c)
    for (int m = 0; m < kNumMechanisms; ++m) ledger_.dissipated[c][m] += sum[L.diss(c, m)];
  for (int w = 0; w < nw; ++w) ledger_.wall_work[w] += sum[L.drive(w)];
  ledger_.elastic = sum[L.elastic()];
  ledger_.kinetic = sum[L.kinetic()];
  ledger_.rotational = sum[L.rotational()];
  ledger_.potential = sum[L.potential()] + potential_offset_;
  ledger_.zone_work += sum[L.zone_work()];
  zone_applied_ = sum[L.zone_force()];
  if (zone_on && !bodies_.empty()) ledger_.zone_work += body_zone_work, zone_applied_ += body_zone_force;
  touching_pairs_ = static_cast<long long>(sum[L.touching()]);
  for (int w = 0; w < nw; ++w) wall_force_[w] = {}, wall_moment_[w] = {};
  for (size_t s = 0; s < nws; ++s) {
    wall_force_[ww_[s]] -= wF_[s];
    wall_moment_[ww_[s]] += wtq_[s];
  }
}

void System::compute_forces() {
  const ContactModel& m = cfg_.model;
  auto roll = [&](auto nl, auto ts) {
    constexpr NormalLaw N = decltype(nl)::value;
    constexpr TangentialStiffness S = decltype(ts)::value;
    switch (m.rolling) {
      case RollingModel::none:
        return compute_forces_t<N, S, RollingModel::none>();
      case RollingModel::cdt:
        return compute_forces_t<N, S, RollingModel::cdt>();
      case RollingModel::epsd:
        return compute_forces_t<N, S, RollingModel::epsd>();
    }
  };
  using HM = std::integral_constant<NormalLaw, NormalLaw::hertz_mindlin>;
  using HY = std::integral_constant<NormalLaw, NormalLaw::hysteretic>;
  using TL = std::integral_constant<TangentialStiffness, TangentialStiffness::linear>;
  using TM = std::integral_constant<TangentialStiffness, TangentialStiffness::mindlin>;
  if (m.normal == NormalLaw::hertz_mindlin)
    roll(HM{}, TM{});
  else if (m.tangential == TangentialStiffness::linear)
    roll(HY{}, TL{});
  else
    roll(HY{}, TM{});
  const bool setup = !ledger_started_;
  if (!bodies_.empty()) {
    const BodyEnergies e = bodies_.finish(p_, setup ? 0.0 : 0.5 * cfg_.dt, cfg_.gravity, zone_.enabled());
    ledger_.kinetic += e.kinetic, ledger_.rotational += e.rotational, ledger_.potential += e.potential;
    if (!std::isfinite(e.kinetic + e.rotational + e.potential))
      fail("NaN or infinite velocity of a rigid body", -1, "",
           "time step too large (dt = " + std::to_string(cfg_.dt) + " s) or invalid body mass/inertia");
  }
  if (setup) ledger_.initial_total = ledger_.total();
}

// ---------------------------------------------------------------------------------------------------------
// Time stepping
// ---------------------------------------------------------------------------------------------------------
void System::step() {
  if (!ledger_started_) {
    rebuild();
    compute_forces();  // setup pass: forces and stored energy of the initial state
    ledger_started_ = true;
  }
  const double dt = cfg_.dt, half = 0.5 * dt;
  const int n = static_cast<int>(p_.size());
  const Box& box = cfg_.box;
  // 1. first half kick + drift; track the largest displacement since the rebuild and granules leaving
  double maxd2 = 0.0;
  int bad = std::numeric_limits<int>::max();
  Vec3* __restrict X = p_.x.data();
  Vec3* __restrict V = p_.v.data();
  Vec3* __restrict W = p_.omega.data();
  const int* __restrict BD = p_.body.data();
  if (!bodies_.empty()) {  // bodies: kick, drift, rotation; places their spheres
    double plen[3];
    for (int k = 0; k < 3; ++k) plen[k] = box.periodic[k] ? box.hi[k] - box.lo[k] : 0.0;
    bodies_.kick_drift(p_, dt, plen);
  }
#pragma omp parallel for schedule(static) reduction(max : maxd2) reduction(min : bad) if (n > kParallelMin)
  for (int p = 0; p < n; ++p) {
    if (BD[p] < 0) {
      V[p] += (half * p_.inv_mass[p]) * p_.force[p];
      W[p] += (half * p_.inv_inertia[p]) * p_.torque[p];
      X[p] += dt * V[p];
    }
    const Vec3 d = X[p] - x0_[p];
    maxd2 = std::max(maxd2, dot(d, d));
    for (int k = 0; k < 3; ++k)
      if (!box.periodic[k] && !(X[p][k] >= box.lo[k] && X[p][k] <= box.hi[k])) bad = std::min(bad, p);
  }
  if (bad != std::numeric_limits<int>::max())
    fail("granule left the domain", bad, "",
         "it passed through a wall or escaped an open side: time step too large, wall too fast, or the box "
         "too "
         "small for the geometry");
  // 2. walls move with their translation velocity
  double wall_disp = 0.0;
  for (int w = 0; w < num_walls(); ++w) {
    Wall& WL = walls_[w];
    WL.point += dt * WL.velocity;
    const Vec3 dp = WL.point - wall_point_at_rebuild_[w];
    const double dn = WL.shape == Wall::Shape::plane ? std::abs(dot(dp, WL.normal))
                                                     : norm(dp - dot(dp, WL.normal) * WL.normal);
    wall_disp = std::max(wall_disp, dn);
  }
  time_ += dt;
  // the screw turns: its surfaces (and a turning end plate) move at most R_bore |phi - phi_rebuild|
  if (screw_)
    wall_disp = std::max(wall_disp, screw_->bore_radius() * std::abs(screw_angle() - screw_phi_at_rebuild_));
  ++step_;
  // 3. neighbor lists
  const double hs = 0.5 * cfg_.skin;
  if (need_rebuild_ || maxd2 > hs * hs || wall_disp > hs) rebuild();
  // 4. forces, second half kick, ledger
  compute_forces();
  // 5. servo walls: P-controller on the wall force (LIGGGHTS mesh/surface/stress/servo)
  for (int w = 0; w < num_walls(); ++w) {
    Wall& WL = walls_[w];
    if (!WL.servo) continue;
    const double push = -dot(wall_force_[w], WL.normal);
    double v = WL.servo_vmax * WL.servo_kp * (WL.servo_target_force - push) / WL.servo_target_force;
    v = std::clamp(v, -WL.servo_vmax, WL.servo_vmax);
    // stops: the next move (point += dt v n) ends on a stop at most
    const double off = dot(WL.point, WL.normal);
    v = std::clamp(v, (WL.servo_offset_min - off) / cfg_.dt, (WL.servo_offset_max - off) / cfg_.dt);
    WL.velocity = v * WL.normal;
  }
}

void System::run(long long nsteps) {
  for (long long k = 0; k < nsteps; ++k) step();
}

// ---------------------------------------------------------------------------------------------------------
// Contact view
// ---------------------------------------------------------------------------------------------------------
std::vector<ContactRecord> System::contacts() const {
  std::vector<ContactRecord> out;
  for (size_t s = 0; s < pa_.size(); ++s) {
    if (!ptouch_[s] && pdiss_[s] == 0.0) continue;
    const int a = pa_[s], b = pb_[s];
    Vec3 d = p_.x[a] - p_.x[b];
    if (pshift_[s] != kNoShift) d -= shifts_[pshift_[s]];
    const double r = norm(d);
    ContactRecord c;
    c.a = a, c.b = b, c.id_a = p_.id[a], c.id_b = p_.id[b];
    c.overlap = p_.radius[a] + p_.radius[b] - r;
    c.normal = (1.0 / r) * d;
    c.point = p_.x[a] - (p_.radius[a] - 0.5 * c.overlap) * c.normal;
    c.normal_force = dot(pF_[s], c.normal);
    c.tangential_force = norm(pF_[s] - c.normal_force * c.normal);
    {
      const double ra = p_.radius[a] - 0.5 * c.overlap, rb = p_.radius[b] - 0.5 * c.overlap;
      const Vec3 vr =
          p_.v[a] - p_.v[b] - cross(p_.omega[a], ra * c.normal) - cross(p_.omega[b], rb * c.normal);
      c.sliding_speed = norm(vr - dot(vr, c.normal) * c.normal);
    }
    c.dissipated = pdiss_[s];
    c.ended = !ptouch_[s];
    out.push_back(c);
  }
  for (size_t s = 0; s < wp_.size(); ++s) {
    if (!wtouch_[s] && wdiss_[s] == 0.0) continue;
    const int p = wp_[s];
    ContactRecord c;
    c.a = p, c.wall = ww_[s], c.id_a = p_.id[p];
    const Vec3 F = wF_[s];
    const Vec3 tq = wtq_[s];
    (void)tq;
    const Wall& WL = walls_[ww_[s]];
    const Vec3 rel = p_.x[p] - WL.point;
    double dist;
    if (wsurf_[s] != kNoSurface) {
      WallContacts wc;
      screw_->query(to_eigen(p_.x[p]), p_.radius[p], screw_angle(), wc, cfg_.skin);
      const int k = find_surface(wc, wsurf_[s], wocc_[s]);
      if (k >= 0) {
        dist = wc.items[k].distance;
        c.normal = from_eigen(wc.items[k].normal);
      } else {
        dist = p_.radius[p];
        const double fm = norm(F);
        c.normal = fm > 0 ? (1.0 / fm) * F : Vec3{0, 0, 1};
      }
    } else if (WL.shape == Wall::Shape::plane) {
      dist = plane_distance(WL, p_.x[p]);
      if (!std::isfinite(dist)) dist = p_.radius[p];
      c.normal = WL.normal;
    } else {
      const Vec3 rad = rel - dot(rel, WL.normal) * WL.normal;
      const double rho = norm(rad);
      const double sg = WL.shape == Wall::Shape::cylinder_inside ? -1.0 : 1.0;
      dist = sg * (rho - WL.radius);
      c.normal = (sg / rho) * rad;
    }
    c.overlap = p_.radius[p] - dist;
    c.point = p_.x[p] - (p_.radius[p] - 0.5 * c.overlap) * c.normal;
    c.normal_force = dot(F, c.normal);
    c.tangential_force = norm(F - c.normal_force * c.normal);
    {
      const double ra = p_.radius[p] - 0.5 * c.overlap;
      const Vec3 vw = WL.velocity + cross(WL.omega, c.point - WL.point);
      const Vec3 vr = p_.v[p] - cross(p_.omega[p], ra * c.normal) - vw;
      c.sliding_speed = norm(vr - dot(vr, c.normal) * c.normal);
    }
    c.dissipated = wdiss_[s];
    c.ended = !wtouch_[s];
    out.push_back(c);
  }
  out.insert(out.end(), retired_.begin(), retired_.end());
  return out;
}

ContactSlots System::contact_slots() const {
  ContactSlots v;
  v.pairs = pa_.size();
  v.pair_a = pa_.data(), v.pair_b = pb_.data(), v.pair_touching = ptouch_.data();
  v.pair_shift = pshift_.data(), v.shifts = shifts_.data();
  v.pair_start = csr_start_.data(), v.pair_entry = csr_entry_.data();
  v.walls = wp_.size();
  v.wall_particle = wp_.data(), v.wall_index = ww_.data(), v.wall_touching = wtouch_.data();
  v.wall_overlap = wdelta_.data(), v.wall_start = wstart_.data();
  v.x = p_.x.data(), v.radius = p_.radius.data();
  return v;
}

std::vector<std::pair<long long, long long>> System::neighbor_pairs() const {
  std::vector<std::pair<long long, long long>> out(pa_.size());
  for (size_t s = 0; s < pa_.size(); ++s) out[s] = {p_.id[pa_[s]], p_.id[pb_[s]]};
  return out;
}

void System::reset_contact_dissipation() {
  std::fill(pdiss_.begin(), pdiss_.end(), 0.0);
  std::fill(wdiss_.begin(), wdiss_.end(), 0.0);
  retired_.clear();
}

}  // namespace gt::dem
