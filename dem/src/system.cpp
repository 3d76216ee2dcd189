// SPDX-License-Identifier: MIT
// System: walls, particles and bodies (adding, removing), the time step, the contact view. The neighbor
// lists are in system_neighbors.cpp, the force pass in system_forces.cpp, checkpoints in
// system_checkpoint.cpp.
// See system.hpp for the scheme and contact_laws.hpp for the force laws.
#include "granutherm/dem/system.hpp"

#include <omp.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <type_traits>

#include "system_internal.hpp"
// common/error.hpp's SimulationError(std::string) trips GCC 12 -Wmissing-field-initializers (designated
// init).
#include "granutherm/common/error.hpp"

namespace gt::dem {

using namespace detail;

namespace {

// Arguments of a sphere to add (add_particle, the spheres of add_body).
void check_sphere(const char* what, long long id, int material, int nmat, double radius) {
  if (id < 0) throw std::invalid_argument(std::string(what) + ": ids must be >= 0");
  if (material < 0 || material >= nmat) throw std::invalid_argument(std::string(what) + ": unknown material");
  if (!(radius > 0)) throw std::invalid_argument(std::string(what) + ": radius must be > 0");
}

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
  if (const char* fixed = std::getenv("GT_FIXED_THREADS"); fixed && std::string(fixed) == "1")
    adaptive_threads_ = false;
  for (int k = 0; k < 3; ++k)
    if (!(cfg_.box.hi[k] > cfg_.box.lo[k])) throw std::invalid_argument("SystemConfig.box: need hi > lo");
  set_guards(cfg_.guards);
  reset_pinches();
  const int nm = mats_.size();
  pconst_.resize(static_cast<size_t>(nm * nm));
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      const Material& A = mats_[a];
      const Material& B = mats_[b];
      const PairProperties& pp = mats_.pair(a, b);
      PairParams& c = pconst_[a * nm + b];
      c.estar = 1.0 / ((1 - A.poisson_ratio * A.poisson_ratio) / A.youngs_modulus() +
                       (1 - B.poisson_ratio * B.poisson_ratio) / B.youngs_modulus());
      c.gstar = 1.0 / ((2 - A.poisson_ratio) / A.shear_modulus + (2 - B.poisson_ratio) / B.shear_modulus);
      const double le = std::log(pp.restitution);
      c.beta = le / std::sqrt(le * le + std::numbers::pi * std::numbers::pi);
      c.ct = std::sqrt(4.0 * c.gstar / c.estar);
      c.mu = pp.friction;
      c.mur = pp.rolling_friction;
      c.ky = cfg_.model.loading_factor * std::min(A.yield_strength, B.yield_strength);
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

std::vector<int> System::add_analytic_walls(std::shared_ptr<const AnalyticWalls> walls,
                                            const std::vector<int>& materials) {
  if (analytic_) throw std::logic_error("add_analytic_walls: the System already has analytic walls");
  if (ledger_started_) throw std::logic_error("add_analytic_walls: add them before the first step");
  if (!walls || walls->surface_count() > AnalyticWalls::kMaxSurfaces ||
      static_cast<int>(materials.size()) != walls->partner_count() || walls->group_count() < 1 ||
      walls->group_count() > AnalyticWalls::kMaxGroups)
    throw std::invalid_argument(
        "add_analytic_walls: need a provider, at most 32 surfaces in 1 to 4 groups, one material each");
  for (int s = 0; s < walls->surface_count(); ++s) {
    const int g = walls->group_of_surface(s);
    if (g < 0 || g >= walls->group_count())
      throw std::invalid_argument("add_analytic_walls: surface " + std::to_string(s) + " in group " +
                                  std::to_string(g) + " of " + std::to_string(walls->group_count()));
    group_of_[s] = static_cast<uint8_t>(g);
  }
  for (int m : materials)
    if (m < 0 || m >= mats_.size()) throw std::invalid_argument("add_analytic_walls: unknown material");
  analytic_ = std::move(walls);
  for (int k = 0; k < analytic_->partner_count(); ++k) {
    const AnalyticWalls::Partner pt = analytic_->partner(k);
    Wall w;
    w.shape = Wall::Shape::analytic;
    w.name = pt.name;
    w.material = materials[static_cast<size_t>(k)];
    w.point = {0, 0, 0};
    w.normal = {0, 0, 1};
    w.omega = {0, 0, pt.omega_z};
    analytic_walls_.push_back(add_wall(w));
  }
  for (int s = 0; s < analytic_->surface_count(); ++s)
    analytic_wall_of_surface_[s] = analytic_walls_.at(static_cast<size_t>(analytic_->partner_of_surface(s)));
  return analytic_walls_;
}

double System::analytic_phase() const {
  return analytic_ ? analytic_->phase(time_) : 0.0;
}

void System::add_force_hook(std::shared_ptr<ForceHook> hook) {
  if (ledger_started_) throw std::logic_error("add_force_hook: add hooks before the first step");
  if (!hook) throw std::invalid_argument("add_force_hook: no hook");
  hooks_.push_back(std::move(hook));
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
  p_.external_force.push_back({});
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
  // motion from an earlier step would have it; the setup pass of the first step overwrites it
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
// Time stepping
// ---------------------------------------------------------------------------------------------------------
void System::step() {
  if (!ledger_started_) {
    rebuild();
    compute_forces();  // setup pass: forces and stored energy of the initial state
    ledger_started_ = true;
  }
  StepProfile* const prof = profile_;
  if (prof) prof->mark = std::chrono::steady_clock::now();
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
  // each thread drifts the particles it kicked in the last force pass (block_balance.hpp); the step's
  // thread count (thread_choice.hpp) holds for its force pass too
  const double step_start = omp_get_wtime();
  const int cap = omp_get_max_threads();
  step_threads_ = n <= kParallelMin ? 1 : adaptive_threads_ ? thread_choice_.threads(cap) : cap;
  const int T = step_threads_;
  particle_balance_.prepare(T, (n + kParticleBlock - 1) / kParticleBlock);
#pragma omp parallel num_threads(T) reduction(max : maxd2) reduction(min : bad)
  for (int v = omp_get_thread_num(); v < T; v += omp_get_num_threads()) {
    const int p1 = std::min(n, particle_balance_.end(v) * kParticleBlock);
    for (int p = particle_balance_.begin(v) * kParticleBlock; p < p1; ++p) {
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
  }
  if (bad != std::numeric_limits<int>::max())
    fail("granule left the domain", bad, "",
         "it passed through a wall or escaped an open side: time step too large, wall too fast, or the box "
         "too "
         "small for the geometry");
  lap(prof, &StepProfile::drift);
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
  // analytic walls move with their phase
  if (analytic_)
    wall_disp = std::max(wall_disp, analytic_->displacement(analytic_phase(), analytic_phase_at_rebuild_));
  ++step_;
  // 3. neighbor lists
  const double hs = 0.5 * cfg_.skin;
  lap(prof, &StepProfile::walls);
  if (need_rebuild_ || maxd2 > hs * hs || wall_disp > hs) rebuild();
  lap(prof, &StepProfile::rebuild);
  // 4. forces, second half kick, ledger (the parts' laps inside)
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
  if (prof) lap(prof, &StepProfile::servo), ++prof->steps;
  if (n > kParallelMin && adaptive_threads_) thread_choice_.record(omp_get_wtime() - step_start);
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
      SurfaceHits hits;
      analytic_->query(p_.x[p], p_.radius[p], analytic_phase(), cfg_.skin, hits);
      const int k = find_surface(hits, wsurf_[s], wocc_[s]);
      if (k >= 0) {
        dist = hits.items[k].distance;
        c.normal = hits.items[k].normal;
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
