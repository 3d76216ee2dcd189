// SPDX-License-Identifier: MIT
// gt::dem::System -- spheres, walls, contact laws, neighbor search, velocity-Verlet integration, energy
// ledger.
//
// Integration (velocity Verlet, kick-drift-kick), per step n -> n+1:
//   v += F dt/(2m), w += T dt/(2I), x += v dt            (F, T from step n; walls move by V dt)
//   rebuild neighbor lists if max |x - x_rebuild| > skin/2 (or a wall moved > skin/2 towards the granules)
//   F_c, T_c per contact slot (pass 1), F = sum_c F_c + m g per granule through a CSR index (pass 2)
//   v += F dt/(2m), w += T dt/(2I); the servo plate sets its velocity from the new wall force.
// Spheres: I = 2/5 m R^2. Pass 2 sums each granule's contacts in a fixed order, so the trajectory is
// bitwise identical for any thread count; the ledger's sums are taken per work block of fixed size (pass 1
// per slot block, pass 2 per particle block) and then over the blocks in order, so they are too.
// Rigid multi-sphere bodies (rigid_body.hpp): their spheres are skipped by the sphere kicks and drift; the
// bodies are kicked, moved and rotated by RigidBodies, which places their spheres; pass 2 leaves their
// contact forces (without gravity) for RigidBodies::finish. Spheres of one body never form a pair.
//
// Energy ledger (all [J]). Per contact and step the work of the contact on its two partners is the
// trapezoid W = 1/2 (F_n + F_{n+1}) . (relative displacement over the step), which is exactly the work
// velocity Verlet applies; the dissipation of that step is D = W_drive - W_particles - Delta U_elastic,
// split by mechanism (normal part -> damping [Hertz] or hysteresis [Walton-Braun], rolling part ->
// rolling, tangential part -> slip plus, for Hertz-Mindlin, tangential damping gamma_t |v_t|^2 dt during
// stick). Walls' drive work is 1/2 (F_n + F_{n+1}) . v_wall dt summed over their contacts. The balance
//   drive_work = Delta(E_kin + E_rot + E_pot + U_elastic) + dissipated
// is then a check (residual), never used to compute a term.
#pragma once

#include <array>
#include <cstdint>
#include <iosfwd>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "granutherm/dem/block_balance.hpp"
#include "granutherm/dem/checkpoint_error.hpp"
#include "granutherm/dem/guards.hpp"
#include "granutherm/dem/hooks.hpp"
#include "granutherm/dem/material.hpp"
#include "granutherm/dem/rigid_body.hpp"
#include "granutherm/dem/step_profile.hpp"
#include "granutherm/dem/thread_choice.hpp"
#include "granutherm/dem/vec3.hpp"

namespace gt::dem {

/// Simulation domain. Periodic axes wrap; on the others a granule outside [lo, hi] is an error.
struct Box {
  Vec3 lo{0, 0, 0};
  Vec3 hi{1, 1, 1};
  std::array<bool, 3> periodic{false, false, false};
};

/// A wall: infinite plane or cylinder (granules inside or outside). Translation `velocity` moves the
/// geometry; `omega` (about `point`) is a surface velocity only, so it must be parallel to the plane normal
/// or the cylinder axis (a turntable, a rotating shaft). Planes: `normal` points towards the granules.
/// Shape::analytic: one partner of the AnalyticWalls added by System::add_analytic_walls() (hooks.hpp); its
/// contacts come from the provider's query, `point` is the origin and `omega` the partner's angular velocity
/// about the world z axis.
struct Wall {
  enum class Shape { plane, cylinder_inside, cylinder_outside, analytic };
  /// A plane that acts on part of itself only (planes only): where the foot of the granule centre on the
  /// plane lies outside the cylinder rho = outside_radius about the world z axis and at y > 0, where the
  /// centre's z is at most max_z, and where the foot's |x| is at most max_abs_x. The walls of an opening
  /// above a horizontal bore are such planes: a granule inside the bore, beyond the opening's end, or in a
  /// groove of the bore beside the opening, never touches them. outside_radius = 0: the whole plane acts.
  /// max_abs_x is configuration, not state: a restore keeps this System's (the checkpoint has no field).
  struct Mask {
    double outside_radius = 0.0;  ///< [m]
    double max_z = 1e300;         ///< [m]
    double max_abs_x = 1e300;     ///< [m]
  };
  Shape shape = Shape::plane;
  std::string name;
  int material = 0;
  Vec3 point{0, 0, 0};     ///< plane: a point on it; cylinder: a point on the axis [m]
  Vec3 normal{0, 0, 1};    ///< plane: unit normal into the granule side; cylinder: unit axis
  double radius = 0.0;     ///< cylinder radius [m]
  Vec3 velocity{0, 0, 0};  ///< translation [m/s]
  Vec3 omega{0, 0, 0};     ///< angular velocity about `point` [rad/s]
  /// Servo (LIGGGHTS mesh/surface/stress/servo, ctrlPV force, P-controller): each step the wall moves
  /// along its normal with v = v_max kp (F_target - F_push)/F_target, clipped to |v| <= v_max, where
  /// F_push = force of the granules on the wall against its normal [N].
  bool servo = false;
  double servo_target_force = 0.0;  ///< [N]
  double servo_vmax = 0.0;          ///< [m/s]
  double servo_kp = 1.0;            ///< [-]
  /// Travel stops of a servo plane: its offset along its normal, dot(point, normal), stays within
  /// [servo_offset_min, servo_offset_max] [m] (a seat and a travel limit); the servo's velocity is cut so
  /// that the next move lands on a stop, never beyond it (the walls' work stays exact).
  double servo_offset_min = -1e300, servo_offset_max = 1e300;
  Mask mask;

  static Wall plane(Vec3 point, Vec3 normal, int material, std::string name = "plane");
  static Wall cylinder(Vec3 point, Vec3 axis, double radius, bool granules_inside, int material,
                       std::string name = "cylinder");
  /// Force-controlled plate. For a pressure target pass target = p * area.
  Wall& with_servo(double target_force, double vmax, double kp = 1.0);
  /// Servo travel stops (see servo_offset_min); throws unless min <= the current offset <= max.
  Wall& with_servo_stops(double offset_min, double offset_max);
};

struct SystemConfig {
  Box box;
  Vec3 gravity{0, 0, -9.81};  ///< [m/s^2]
  double dt = 0.0;            ///< [s]; use compute_time_step()
  double skin = 0.0;          ///< Verlet skin [m]; 0 -> 0.1 * smallest diameter at first build
  ContactModel model;
  Guards guards;       ///< what stops the run, what is a pinch (guards.hpp); not state
  int pinch_axis = 2;  ///< pinches are binned along this axis of the box (0 x, 1 y, 2 z)
};

/// The constants of one material pair's contact law (contact_laws.hpp), built by the System from the
/// MaterialTable: effective Young's and shear moduli E*, G* [Pa], damping ratio beta = ln e / sqrt(ln^2 e +
/// pi^2), ct = sqrt(4 G*/E*), sliding and rolling friction mu, mu_r, plastic limit k_y = 5 min(Y_a, Y_b)
/// [Pa], 1/e^2.
struct PairParams {
  double estar, gstar, beta, ct, mu, mur, ky, inv_e2;
};

/// What a contact law needs of the step: the hysteretic law's kappa, the history increment time hdt (0 in
/// the setup pass) and the time step dt [s].
struct StepParams {
  double kappa = 0.0, hdt = 0.0, dt = 0.0;
};

/// The instruction set of the pair pass's vector kernel (dem/src/system_pairs.cpp). Both give the same bits
/// (the same IEEE operations in the same order, no FMA); `automatic` (the default) takes AVX2 where the CPU
/// has it, or what the environment variable GT_SIMD (sse2, avx2) names. Process-wide; avx2 falls back to sse2
/// on a CPU without it.
enum class SimdPath { automatic, sse2, avx2 };
void set_simd_path(SimdPath path);
SimdPath simd_path();  // the path in use (never automatic)

namespace detail {
struct ForcePass;
struct ForceBlocks;
struct ThreadSums;
}  // namespace detail

/// Structure of arrays; index order changes at every neighbor rebuild (spatial sort), `id` does not.
struct Particles {
  std::vector<long long> id;
  std::vector<int> material;
  std::vector<double> radius, mass, inv_mass, inertia, inv_inertia;
  std::vector<Vec3> x, v, omega, force, torque;
  /// Rigid body of the sphere (index into System::bodies(), renumbered when bodies are removed), -1 for a
  /// free sphere. Body spheres carry the body's mass (contact damping) and 1/I_min (rolling limiter);
  /// force/torque hold their contacts only.
  std::vector<int> body;
  /// Force of the force hooks (hooks.hpp) on the sphere in the last step [N]; for a rigid body the force on
  /// the whole body (at its centre of mass), on its first sphere, 0 on the others.
  std::vector<Vec3> external_force;
  size_t size() const { return id.size(); }
};

/// Mechanisms and classes of the dissipation ledger.
enum Mechanism { kNormalHysteresis = 0, kTangentialSlip = 1, kRolling = 2, kDamping = 3, kNumMechanisms = 4 };

struct EnergyLedger {
  double kinetic = 0.0, rotational = 0.0, potential = 0.0, elastic = 0.0;  ///< current state [J]
  double initial_total = 0.0;  ///< kinetic+rotational+potential+elastic at the first step [J]
  /// dissipated[c][m]: class c = 0 granule-granule, 1 + w for wall w; mechanism m [J]
  std::vector<std::array<double, kNumMechanisms>> dissipated;
  std::vector<double> wall_work;  ///< work done by each wall on the granules (drive, servo) [J]
  double hook_work = 0.0;         ///< work of the force hooks on the granules [J]
  /// Energy (kinetic, rotational, potential, elastic of their contacts) that granules brought in when
  /// added after the first step, and took out when removed [J].
  double carried_in = 0.0, carried_out = 0.0;
  double total() const { return kinetic + rotational + potential + elastic; }
  double total_dissipated() const;
  double total_wall_work() const;
  /// Dissipated by class c (0 granule-granule, 1 + w wall w), all mechanisms [J].
  double class_dissipated(int c) const {
    const auto& d = dissipated.at(static_cast<size_t>(c));
    return d[0] + d[1] + d[2] + d[3];
  }
  /// Dissipated by mechanism m, all classes [J].
  double mechanism_dissipated(int m) const {
    double s = 0.0;
    for (const auto& d : dissipated) s += d[static_cast<size_t>(m)];
    return s;
  }
  /// drive work + hook work + carried in - carried out - (E - E0) - dissipated [J]
  double residual() const {
    return total_wall_work() + hook_work + carried_in - carried_out - (total() - initial_total) -
           total_dissipated();
  }
};

/// One contact, for coupling (thermal partition, output). For a wall contact `b` is -1 and `wall` >= 0.
struct ContactRecord {
  int a = -1;     ///< particle index (current order)
  int b = -1;     ///< partner particle index, or -1
  int wall = -1;  ///< wall index, or -1
  long long id_a = -1, id_b = -1;
  double overlap = 0.0;           ///< [m]
  Vec3 normal;                    ///< unit, from partner (b or wall) towards a
  Vec3 point;                     ///< contact point [m]
  double normal_force = 0.0;      ///< F_n along `normal` on a [N]
  double dissipated = 0.0;        ///< since the last reset_contact_dissipation() [J]
  bool ended = false;             ///< contact has separated since the last reset (kept until then)
  double tangential_force = 0.0;  ///< |F - (F.n) n| in the last step [N]
  double sliding_speed = 0.0;     ///< |tangential relative velocity| at the contact point [m/s]
};

/// Zero-copy, read-only view of the contact slots after the last force pass, for passes that run every
/// step over the contacts (explicit contact conduction, say): no copy, no allocation. Valid until the next
/// step(), rebuild or particle change. All indices are current particle indices.
///  - Pair slots s < pairs (half list): granules pair_a[s], pair_b[s]; touching iff pair_touching[s] != 0
///    (overlap > 0 in the last force pass); pair_separation(s) = x_a - x_b of the periodic image used.
///  - pair_start/pair_entry: per-particle CSR over the pair slots; entries pair_entry[pair_start[p] ..
///    pair_start[p + 1]) are 2 s + side (side 0: p is pair_a[s], 1: p is pair_b[s]), in slot order.
///  - Wall slots e < walls, sorted by particle (wall_start[p] .. wall_start[p + 1]): particle
///    wall_particle[e] against wall wall_index[e]; touching iff wall_touching[e] != 0, with overlap
///    wall_overlap[e] [m] (0 when not touching).
struct ContactSlots {
  size_t pairs = 0;
  const int* pair_a = nullptr;
  const int* pair_b = nullptr;
  const uint8_t* pair_touching = nullptr;
  const uint8_t* pair_shift = nullptr;  ///< periodic image code, index into `shifts`
  const Vec3* shifts = nullptr;         ///< 27 image offsets (code 13 = none)
  const int* pair_start = nullptr;
  const int* pair_entry = nullptr;
  size_t walls = 0;
  const int* wall_particle = nullptr;
  const int* wall_index = nullptr;
  const uint8_t* wall_touching = nullptr;
  const double* wall_overlap = nullptr;
  const int* wall_start = nullptr;
  const Vec3* x = nullptr;         ///< particle positions
  const double* radius = nullptr;  ///< particle radii

  Vec3 pair_separation(size_t s) const { return x[pair_a[s]] - x[pair_b[s]] - shifts[pair_shift[s]]; }
};

class System {
 public:
  System(SystemConfig config, MaterialTable materials);

  int add_wall(const Wall& w);
  /// Adds walls given by an exact query (hooks.hpp): one Wall per partner of `walls`, in the provider's
  /// order, with materials[k] for partner k. Once per System, before the first step. Returns the partners'
  /// wall indices.
  std::vector<int> add_analytic_walls(std::shared_ptr<const AnalyticWalls> walls,
                                      const std::vector<int>& materials);
  const AnalyticWalls* analytic_walls() const { return analytic_.get(); }
  /// Current phase of the analytic walls (0 without them).
  double analytic_phase() const;
  /// Analytic-wall contacts found in the wall pass without a slot from the last rebuild (the contact was
  /// skipped for that step and a rebuild forced). Expected 0; see dem/README.md.
  long long analytic_missed_contacts() const { return analytic_missed_; }
  /// Adds a body force applied in every force pass after the contact forces (hooks.hpp), before the first
  /// step. Its work goes to ledger().hook_work; its state is in the checkpoint.
  void add_force_hook(std::shared_ptr<ForceHook> hook);
  int num_force_hooks() const { return static_cast<int>(hooks_.size()); }
  const ForceHook& force_hook(int h) const { return *hooks_.at(static_cast<size_t>(h)); }
  ForceHook& force_hook(int h) { return *hooks_.at(static_cast<size_t>(h)); }
  /// Overlaps above guards.pinch_overlap_fraction that did not stop the run (guards.hpp), since the first
  /// step; in the checkpoint.
  const Pinches& pinches() const { return pinches_; }
  /// What stops the run and what is a pinch; may change between steps and after restore_checkpoint (the
  /// checkpoint keeps no guards). Throws std::invalid_argument outside the ranges in guards.hpp.
  void set_guards(const Guards& g);
  const Guards& guards() const { return cfg_.guards; }
  /// Adds a sphere (mass from the material density). Returns its current index. Ids must be >= 0, unique.
  int add_particle(long long id, int material, double radius, Vec3 x, Vec3 v = {}, Vec3 omega = {});
  /// Adds a rigid multi-sphere body (rigid_body.hpp); its spheres get ids first_id .. first_id + n - 1.
  /// `shape` is in the principal frame; q turns it into the world; omega is the world angular velocity.
  /// Returns the body index. Contacts between spheres of one body are never formed. Before the first step or
  /// between two steps: after the first step the caller places it free of contacts (no overlap with spheres
  /// or walls; nothing is checked), its kinetic (1/2 m v^2 + 1/2 omega_b . I omega_b) and potential
  /// (-m g . x) energy is added to ledger().carried_in, and its first half kick is that of gravity alone.
  int add_body(long long first_id, int material, const BodyShape& shape, Vec3 x, Quat q = {}, Vec3 v = {},
               Vec3 omega = {});
  const RigidBodies& bodies() const { return bodies_; }
  /// Removes a free sphere (not a body sphere: remove_body); the arrays are compacted at the next (forced)
  /// neighbor rebuild. After the first step the energy it takes along (kinetic, rotational, potential and
  /// the elastic energy of its touching contacts, as of the last step; a pair of two spheres leaving in the
  /// same batch counts once) is added to ledger().carried_out, and its partners' forces of the last step
  /// lose its contacts (their next half kick is that of the system without it); likewise add_particle()
  /// after the first step adds the new sphere's energy to ledger().carried_in.
  void remove_particle(long long id);
  /// Removes the free sphere at current index i (see remove_particle).
  void remove_particle_at(int i);
  /// Removes rigid body b (current index) with all its spheres, by the rules of remove_particle: applied at
  /// the next step's (forced) rebuild; after the first step its kinetic, rotational and potential energy
  /// and the elastic energy of its spheres' touching contacts (with spheres not leaving in the same batch,
  /// and walls) go to ledger().carried_out. When it is applied, the bodies after b move down by one (body
  /// order is kept) and Particles::body is renumbered: body indices held across a step() that applies a
  /// removal are stale; first_sphere_id(b) is the stable key. Until then bodies() still lists b (and it
  /// still moves in that step's first half); a second call for b does nothing.
  void remove_body(int b);

  void step();
  void run(long long n);

  double time() const { return time_; }
  long long step_count() const { return step_; }
  double dt() const { return cfg_.dt; }
  double skin() const { return cfg_.skin; }
  const SystemConfig& config() const { return cfg_; }
  const MaterialTable& materials() const { return mats_; }
  const Particles& particles() const { return p_; }
  /// Mutable state for setup (positions, velocities). Changing x forces a rebuild.
  Particles& particles_mutable() {
    need_rebuild_ = true;
    return p_;
  }
  int num_walls() const { return static_cast<int>(walls_.size()); }
  /// Threads of the last step (thread_choice.hpp: the cap, or one where that was faster); a coupled pass
  /// of the same step (contact conduction) uses as many.
  int step_threads() const { return step_threads_; }
  /// Adaptive (the default): a step uses one thread where the probes found that faster than the cap
  /// (thread_choice.hpp). Off: every step uses the cap (benchmarks, tests of the parallel path). The
  /// environment variable GT_FIXED_THREADS=1 turns it off for every System of a process.
  void set_adaptive_threads(bool on) { adaptive_threads_ = on; }
  const Wall& wall(int w) const { return walls_.at(w); }
  Wall& wall_mutable(int w) { return walls_.at(w); }

  const EnergyLedger& ledger() const { return ledger_; }
  /// Force of the granules on wall w in the last step [N].
  Vec3 wall_force(int w) const { return wall_force_.at(w); }
  /// Torque of the granules on wall w about the line (origin, axis) [N m]; rolling reactions included.
  double wall_torque(int w, Vec3 axis, Vec3 origin) const;

  /// Copies every contact (touching, or with dissipation since the last reset) into records.
  std::vector<ContactRecord> contacts() const;
  /// The contact slots in place (no copy), for per-step passes; see ContactSlots.
  ContactSlots contact_slots() const;
  void reset_contact_dissipation();
  /// Granule-granule contacts with overlap > 0 in the last step.
  long long touching_pairs() const { return touching_pairs_; }
  long long rebuild_count() const { return rebuilds_; }
  size_t pair_slots() const { return pa_.size(); }
  /// Rebuilds the neighbor lists now (after moving particles by hand); history is kept.
  void force_rebuild() { rebuild(); }
  /// Id pairs (lower id first) of the current granule-granule neighbor list, in slot order.
  std::vector<std::pair<long long, long long>> neighbor_pairs() const;
  size_t wall_slots() const { return wp_.size(); }
  /// Attaches a wall-clock profile of the steps' parts (step_profile.hpp; benchmarks), or detaches it
  /// (nullptr). The caller keeps it alive while attached.
  void set_step_profile(StepProfile* profile) { profile_ = profile; }

  /// Checkpoint/restart (system_checkpoint.cpp; format in dem/README.md). save_checkpoint writes, between
  /// two steps, everything that influences later steps (particles, rigid bodies, contact history, neighbor
  /// and wall slots, walls' positions/velocities/servo state, analytic walls' phase at the last rebuild, the
  /// force hooks' state, ledger, counters, pending removals) as raw bytes, with a magic, a format version,
  /// the counts and a checksum. restore_checkpoint continues bit-identically (at any thread count) on a
  /// System built for the same case: the same SystemConfig (the skin may be 0, then the checkpoint's is
  /// taken) and MaterialTable, the same walls added in the same order (shape, material and name must match;
  /// their state is taken from the checkpoint) and, if the run had one, add_analytic_walls with the same
  /// provider (the same parameters()) and the same force hooks. Particles and bodies it already holds are
  /// replaced; it may have stepped. Throws CheckpointError (a std::runtime_error) naming the reason for a
  /// truncated or corrupted checkpoint, another format version or byte order, or a different case; *this is
  /// then unchanged. Files: gt::coupling::write_dem_checkpoint (atomic).
  void save_checkpoint(std::ostream& out) const;
  /// How restore_checkpoint treats the operating point. same_case: all of it is checked and taken from the
  /// checkpoint. operating_point (a warm start at another operating point): the time step, the pair table
  /// (frictions, restitution, rolling friction) and the analytic walls' parameters are not compared and stay
  /// this System's, as do the walls' velocity, angular velocity and servo settings (target force, speed
  /// limit, gain, stops); the caller checks that the geometry is the same. Positions, contacts with their
  /// history, the walls' positions, the ledger and the clock come from the checkpoint.
  enum class Restore { same_case, operating_point };
  void restore_checkpoint(std::istream& in, Restore how = Restore::same_case);

 private:
  void rebuild();
  void compute_forces();
  // appends a sphere (no checks, no ledger), returns its index
  int append_sphere(long long id, int material, double radius, Vec3 x, Vec3 v, Vec3 omega, double m,
                    double I);
  bool removal_pending(long long id) const;
  // elastic energy of sphere i's touching contacts (pairs with a partner not leaving, walls) as of the last
  // step; takes the pair contacts out of the partners' last forces (and their bodies')
  double detach_contacts(int i);
  // The force pass (system_forces.cpp): blocks of pair slots and of wall slots, then (after a barrier)
  // blocks of particles (gather of each particle's contacts, force hooks, second half kick), handed to the
  // threads dynamically; then the reductions over the blocks in order.
  template <NormalLaw NL, TangentialStiffness TS, RollingModel RM>
  void compute_forces_t();
  detail::ForcePass force_pass_constants() const;
  detail::ForceBlocks force_blocks(int threads);
  ForceHookView force_hook_view(const detail::ForcePass& fp);
  template <class Law>
  void pair_pass(const detail::ForcePass& fp, size_t s0, size_t s1, detail::ThreadSums& ts);
  template <class Law>
  void wall_pass(const detail::ForcePass& fp, size_t s0, size_t s1, detail::ThreadSums& ts);
  uint32_t query_groups(const detail::ForcePass& fp, int p, double* budget) const;
  void set_wall_budgets(const detail::ForcePass& fp, const SurfaceHits& hits, uint32_t asked,
                        double* budget) const;
  void gather(int p0, int p1);
  void wall_forces();
  void kick(const detail::ForcePass& fp, int p0, int p1, detail::ThreadSums& ts);
  void finish_force_pass(const detail::ForcePass& fp, const detail::ForceBlocks& blocks,
                         const std::vector<detail::ThreadSums>& threads, const ForceHookView& hooks);
  // system_guards.cpp: what stops the run (a diagnosis) and what is recorded (pinches)
  void report_failures(const std::vector<detail::ThreadSums>& threads) const;
  void record_pinches(const detail::ForcePass& fp, const std::vector<detail::ThreadSums>& threads,
                      const double* dissipated);
  void check_energy();
  void reset_pinches();
  Vec3 shift_vector(uint8_t code) const { return shifts_[code]; }
  [[noreturn]] void fail(const std::string& cause, int particle, const std::string& contact,
                         const std::string& hint) const;

  // Every member below is in the checkpoint (system_checkpoint.cpp): saved there, or derived from the case
  // the restoring System is built for (pconst_, shifts_, analytic_, analytic_walls_,
  // analytic_wall_of_surface_, hooks_, whose own state the hooks save). A member added here must be added to
  // save_checkpoint/restore_checkpoint (and the format version bumped); a static_assert on sizeof(System)
  // there and the round-trip tests (tests/feed/test_checkpoint.cpp) catch a forgotten one.
  SystemConfig cfg_;
  MaterialTable mats_;
  std::vector<PairParams> pconst_;  // [mat_a * nm + mat_b]
  std::vector<Wall> walls_;
  std::vector<Vec3> wall_point_at_rebuild_;
  Particles p_;
  RigidBodies bodies_;
  std::vector<Vec3> x0_;  // positions at the last rebuild
  std::vector<long long> pending_removal_;

  // pair slots (half list, a has the lower id)
  std::vector<int> pa_, pb_;
  std::vector<uint8_t> pshift_, ptouch_;
  std::vector<Vec3> pshear_, proll_, pF_, pTa_, pTb_;
  std::vector<double> pdmax_, pun_, puel_, pdiss_;
  std::vector<int> csr_start_, csr_entry_;  // entry = slot*2 + side (0: a, 1: b)

  // wall slots, sorted by particle
  std::vector<int> wp_, ww_, wstart_;
  std::vector<uint8_t> wtouch_;
  std::vector<uint8_t> wsurf_, wocc_;  // analytic-wall slots: surface and occurrence; kNoSurface otherwise
  std::vector<Vec3> wshear_, wroll_, wF_, wT_, wtq_;
  std::vector<double> wdmax_, wun_, wuel_, wdiss_;
  std::vector<double> wdelta_;  // overlap of the last force pass, 0 when not touching (ContactSlots)

  std::vector<ContactRecord> retired_;
  std::array<Vec3, 27> shifts_{};

  std::shared_ptr<const AnalyticWalls> analytic_;
  std::vector<int> analytic_walls_;  // wall index of each partner
  std::array<int, AnalyticWalls::kMaxSurfaces> analytic_wall_of_surface_{};
  double analytic_phase_at_rebuild_ = 0.0;
  long long analytic_missed_ = 0;
  Pinches pinches_;

  std::vector<std::shared_ptr<ForceHook>> hooks_;

  EnergyLedger ledger_;
  std::vector<Vec3> wall_force_, wall_moment_;  // moment about the world origin
  double potential_offset_ = 0.0;
  long long touching_pairs_ = 0;
  double dissipated_peak_ = 0.0;  // the highest total dissipation so far (check_energy)
  long long rebuilds_ = 0;
  bool need_rebuild_ = true;
  bool ledger_started_ = false;
  double time_ = 0.0;
  long long step_ = 0;

  // Not state (not in the checkpoint): the opt-in profile of the steps' parts (set_step_profile).
  StepProfile* profile_ = nullptr;
  // the threads' ranges of particle blocks for the contacts and for the particles' own loops (load balance
  // only: not state, not written)
  detail::BlockBalance contact_balance_, particle_balance_;
  detail::ThreadChoice thread_choice_;  // threads of a step: the cap, or one when that is faster
  int step_threads_ = 1;                // this step's
  bool adaptive_threads_ = true;
  std::vector<double> block_sums_;  // the force pass's ledger sums per work block (scratch, not written)
  // Query skipping of the analytic walls (wall_pass): per sphere and surface group, a lower bound of the
  // gap, reduced each step by the sphere's and the surfaces' motion; a group is queried only when its bound
  // is <= 0. Reset at every rebuild and restore (then every sphere is queried in full); not state.
  std::vector<double> wall_budget_;
  double analytic_phase_last_ = std::numeric_limits<double>::quiet_NaN();
  std::array<uint8_t, AnalyticWalls::kMaxSurfaces> group_of_{};  // the analytic walls' surface groups
  void reset_wall_budgets() {
    wall_budget_.clear();
    analytic_phase_last_ = std::numeric_limits<double>::quiet_NaN();
  }
};

}  // namespace gt::dem
