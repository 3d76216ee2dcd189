// SPDX-License-Identifier: MIT
// System::save_checkpoint / restore_checkpoint: the complete dynamic state of a System between two steps,
// so that a restored run continues bit-identically. Layout (checkpoint_io.hpp: raw bytes, machine byte
// order, FNV-1a 64 checksum at the end; vectors as u64 count + elements):
//   "GTDEMSYS", u32 format version, u32 byte-order mark
//   SIZE  counts: materials, walls, analytic walls (0/1), force hooks, particles, bodies, body spheres, pair
//         slots, wall slots
//   CASE  config (box, gravity, dt, model, max overlap, skin), materials and pair table, the analytic walls'
//         parameters() and partner walls, the force hooks' names, walls' shape/material/name: compared with
//         the restoring System (skin: see system.hpp)
//   PART  particle arrays (all of Particles) and the positions at the last rebuild
//   BODY  RigidBodies arrays
//   PAIR  pair slots with their history arrays, CSR index
//   WSLT  wall slots with their history arrays
//   RETD  retired contact records
//   WALL  walls' state (point, normal, radius, velocity, omega, servo, mask), wall points at the last
//         rebuild, wall forces and moments
//   ANLY  analytic walls' phase at the last rebuild, missed contacts, large overlaps
//   HOOK  each force hook's state()
//   LEDG  energy ledger
//   MISC  potential offset, touching pairs, rebuilds, need_rebuild, ledger_started, time, step, pending
//         removals
//   END   u64 checksum
// Restoring reads into a copy of *this, checks the checksum and the structure (sizes, indices in range),
// and only then replaces *this.
#include <algorithm>
#include <cstring>
#include <istream>
#include <ostream>
#include <string>

#include "granutherm/common/checkpoint_io.hpp"
#include "granutherm/dem/system.hpp"
#include "system_internal.hpp"

namespace gt::dem {

using detail::kNoSurface;

namespace {

constexpr char kMagic[9] = "GTDEMSYS";
constexpr uint32_t kVersion = 8;  // 2: wall-slot overlaps (ContactSlots); 3: a force field's mass; 4: large
                                  // overlaps; 5: analytic surface ids renumbered, servo stops, plane masks in
                                  // z; 6: analytic walls and force hooks as extension points (hooks.hpp),
                                  // external_force per sphere; 7: pinches (guards.hpp) for the large
                                  // overlaps, the guards no longer written (not state); 8: the hysteretic
                                  // law's loading factor (7 is read as EDEM's 5)
constexpr uint32_t kOldestVersion = 7;
constexpr int kShiftCodes = 27;

// A forgotten member: these sizes change when a member is added to (or removed from) a class whose state the
// checkpoint writes field by field. Add the member to save_checkpoint/restore_checkpoint, bump kVersion, then
// update the size here (the check is for libstdc++ on x86-64, the project's platform).
#if defined(__GLIBCXX__) && defined(__x86_64__)
#define GT_CKPT_SIZE(T, n)                                                                  \
  static_assert(sizeof(T) == (n),                                                           \
                "a member of " #T                                                           \
                " was added or removed: add it to the checkpoint (system_checkpoint.cpp), " \
                "bump kVersion, then update this size")
// 2768 + profile_ (a benchmark's clock), contact/particle_balance_ (the threads' shares), block_sums_
// (scratch of a force pass), wall_budget_, analytic_phase_last_ and group_of_ (the wall pass's query
// skipping), thread_choice_ and step_threads_ (the threads of a step): none of them is state, none is written
GT_CKPT_SIZE(System, 3160);
GT_CKPT_SIZE(Particles, 336);
GT_CKPT_SIZE(RigidBodies, 288);
GT_CKPT_SIZE(Wall, 224);  // + mask.max_abs_x: configuration from the case, not written (system.hpp)
GT_CKPT_SIZE(SystemConfig, 160);
GT_CKPT_SIZE(Box, 56);
GT_CKPT_SIZE(ContactModel, 32);
GT_CKPT_SIZE(Material, 64);
GT_CKPT_SIZE(PairProperties, 24);
GT_CKPT_SIZE(MaterialTable, 48);
GT_CKPT_SIZE(EnergyLedger, 112);
GT_CKPT_SIZE(ContactRecord, 128);
#undef GT_CKPT_SIZE
#endif
static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Quat) == 4 * sizeof(double),
              "Vec3 and Quat are written as raw doubles");

void write3(ckpt::Writer& w, const Vec3& v) {
  w.pod(v);
}
Vec3 read3(ckpt::Reader& r, const char* field) {
  return r.pod<Vec3>(field);
}

// Comparison of the checkpoint's case with the restoring System's.
struct SameCase {
  ckpt::Reader& r;
  bool operating_point = false;  // Restore::operating_point: the operating point's values are not compared
  void f64_unless_operating_point(const std::string& field, double here) const {
    if (!operating_point) return f64(field, here);
    r.pod<double>(field.c_str());
  }
  [[noreturn]] void differ(const std::string& field, const std::string& ck, const std::string& here) const {
    r.fail("from a different case: " + field + " is " + ck + " in the checkpoint, " + here + " here");
  }
  void f64(const std::string& field, double here) const {
    const auto ck = r.pod<double>(field.c_str());
    if (std::memcmp(&ck, &here, sizeof ck) != 0) differ(field, ckpt::num(ck), ckpt::num(here));
  }
  void vec3(const std::string& field, const Vec3& here) const {
    f64(field + ".x", here.x), f64(field + ".y", here.y), f64(field + ".z", here.z);
  }
  void i64(const std::string& field, long long here) const {
    const auto ck = r.pod<int64_t>(field.c_str());
    if (ck != here) differ(field, std::to_string(ck), std::to_string(here));
  }
  void boolean(const std::string& field, bool here) const {
    const bool ck = r.boolean(field.c_str());
    if (ck != here) differ(field, ck ? "true" : "false", here ? "true" : "false");
  }
  void str(const std::string& field, const std::string& here) const {
    const std::string ck = r.str(field.c_str());
    if (ck != here) differ(field, "\"" + ck + "\"", "\"" + here + "\"");
  }
};

void write_record(ckpt::Writer& w, const ContactRecord& c) {
  w.pod(static_cast<int32_t>(c.a)), w.pod(static_cast<int32_t>(c.b)), w.pod(static_cast<int32_t>(c.wall));
  w.pod(static_cast<int64_t>(c.id_a)), w.pod(static_cast<int64_t>(c.id_b));
  w.pod(c.overlap), write3(w, c.normal), write3(w, c.point), w.pod(c.normal_force), w.pod(c.dissipated);
  w.boolean(c.ended);
  w.pod(c.tangential_force), w.pod(c.sliding_speed);
}
ContactRecord read_record(ckpt::Reader& r) {
  ContactRecord c;
  c.a = r.pod<int32_t>("retired.a"), c.b = r.pod<int32_t>("retired.b"),
  c.wall = r.pod<int32_t>("retired.wall");
  c.id_a = r.pod<int64_t>("retired.id_a"), c.id_b = r.pod<int64_t>("retired.id_b");
  c.overlap = r.pod<double>("retired.overlap");
  c.normal = read3(r, "retired.normal"), c.point = read3(r, "retired.point");
  c.normal_force = r.pod<double>("retired.normal_force"), c.dissipated = r.pod<double>("retired.dissipated");
  c.ended = r.boolean("retired.ended");
  c.tangential_force = r.pod<double>("retired.tangential_force");
  c.sliding_speed = r.pod<double>("retired.sliding_speed");
  return c;
}

// Offsets array (CSR start): empty, or non-decreasing from 0 to `total` with at most max_size entries.
bool valid_starts(const std::vector<int>& s, size_t max_size, size_t total) {
  if (s.empty()) return total == 0;
  if (s.size() > max_size || s.front() != 0 || static_cast<size_t>(s.back()) != total) return false;
  for (size_t k = 1; k < s.size(); ++k)
    if (s[k] < s[k - 1]) return false;
  return true;
}

}  // namespace

void System::save_checkpoint(std::ostream& out) const {
  ckpt::Writer w(out, kMagic, kVersion);
  const int nm = mats_.size(), nw = num_walls();

  w.tag("SIZE");
  for (size_t c : {static_cast<size_t>(nm), static_cast<size_t>(nw), static_cast<size_t>(analytic_ ? 1 : 0),
                   hooks_.size(), p_.size(), static_cast<size_t>(bodies_.size()), bodies_.offset_.size(),
                   pa_.size(), wp_.size()})
    w.count(c);

  w.tag("CASE");
  write3(w, cfg_.box.lo), write3(w, cfg_.box.hi);
  for (bool b : cfg_.box.periodic) w.boolean(b);
  write3(w, cfg_.gravity);
  w.pod(cfg_.dt);
  w.pod(static_cast<int64_t>(cfg_.model.normal)), w.pod(static_cast<int64_t>(cfg_.model.tangential));
  w.pod(cfg_.model.kappa), w.pod(static_cast<int64_t>(cfg_.model.rolling));
  w.pod(cfg_.model.loading_factor);
  w.pod(cfg_.skin);
  for (int a = 0; a < nm; ++a) {
    const Material& m = mats_[a];
    w.str(m.name), w.pod(m.density), w.pod(m.shear_modulus), w.pod(m.poisson_ratio), w.pod(m.yield_strength);
  }
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      const PairProperties& pp = mats_.pair(a, b);
      w.pod(pp.restitution), w.pod(pp.friction), w.pod(pp.rolling_friction);
    }
  if (analytic_) {
    const auto params = analytic_->parameters();
    w.count(params.size());
    for (const auto& [name, v] : params) w.str(name), w.pod(v);
    w.vec(analytic_walls_);
  }
  for (const auto& h : hooks_) w.str(h->name());
  for (const Wall& W : walls_)
    w.pod(static_cast<int64_t>(W.shape)), w.pod(static_cast<int64_t>(W.material)), w.str(W.name);

  w.tag("PART");
  w.vec(p_.id), w.vec(p_.material), w.vec(p_.radius), w.vec(p_.mass), w.vec(p_.inv_mass), w.vec(p_.inertia);
  w.vec(p_.inv_inertia), w.vec(p_.x), w.vec(p_.v), w.vec(p_.omega), w.vec(p_.force), w.vec(p_.torque);
  w.vec(p_.body), w.vec(p_.external_force);
  w.vec(x0_);

  w.tag("BODY");
  const RigidBodies& B = bodies_;
  w.vec(B.first_id_), w.vec(B.start_), w.vec(B.offset_), w.vec(B.index_), w.vec(B.mass_), w.vec(B.I_);
  w.vec(B.x_), w.vec(B.v_), w.vec(B.wb_), w.vec(B.F_), w.vec(B.T_), w.vec(B.q_);

  w.tag("PAIR");
  w.vec(pa_), w.vec(pb_), w.vec(pshift_), w.vec(ptouch_), w.vec(pshear_), w.vec(proll_), w.vec(pF_);
  w.vec(pTa_), w.vec(pTb_), w.vec(pdmax_), w.vec(pun_), w.vec(puel_), w.vec(pdiss_);
  w.vec(csr_start_), w.vec(csr_entry_);

  w.tag("WSLT");
  w.vec(wp_), w.vec(ww_), w.vec(wstart_), w.vec(wtouch_), w.vec(wsurf_), w.vec(wocc_), w.vec(wshear_);
  w.vec(wroll_), w.vec(wF_), w.vec(wT_), w.vec(wtq_), w.vec(wdmax_), w.vec(wun_), w.vec(wuel_), w.vec(wdiss_),
      w.vec(wdelta_);

  w.tag("RETD");
  w.count(retired_.size());
  for (const ContactRecord& c : retired_) write_record(w, c);

  w.tag("WALL");
  for (const Wall& W : walls_) {
    write3(w, W.point), write3(w, W.normal), w.pod(W.radius), write3(w, W.velocity), write3(w, W.omega);
    w.boolean(W.servo), w.pod(W.servo_target_force), w.pod(W.servo_vmax), w.pod(W.servo_kp);
    w.pod(W.mask.outside_radius), w.pod(W.servo_offset_min), w.pod(W.servo_offset_max), w.pod(W.mask.max_z);
  }
  w.vec(wall_point_at_rebuild_), w.vec(wall_force_), w.vec(wall_moment_);

  w.tag("ANLY");
  w.pod(analytic_phase_at_rebuild_), w.pod(static_cast<int64_t>(analytic_missed_));
  w.vec(pinches_.classes), w.vec(pinches_.axial);

  w.tag("HOOK");
  for (const auto& h : hooks_) w.vec(h->state());

  w.tag("LEDG");
  const EnergyLedger& L = ledger_;
  w.pod(L.kinetic), w.pod(L.rotational), w.pod(L.potential), w.pod(L.elastic), w.pod(L.initial_total);
  w.vec(L.dissipated), w.vec(L.wall_work);
  w.pod(L.hook_work), w.pod(L.carried_in), w.pod(L.carried_out);

  w.tag("MISC");
  w.pod(potential_offset_), w.pod(dissipated_peak_), w.pod(static_cast<int64_t>(touching_pairs_)),
      w.pod(static_cast<int64_t>(rebuilds_));
  w.boolean(need_rebuild_), w.boolean(ledger_started_);
  w.pod(time_), w.pod(static_cast<int64_t>(step_));
  w.vec(pending_removal_);

  w.tag("END ");
  w.finish("System::save_checkpoint");
}

void System::restore_checkpoint(std::istream& in, Restore how) {
  ckpt::Reader r(in, kMagic, kOldestVersion, kVersion, "System checkpoint");
  const bool keep_operating_point = how == Restore::operating_point;
  const SameCase same{r, keep_operating_point};
  const int nm = mats_.size(), nw = num_walls();

  r.tag("SIZE");
  const uint64_t ck_nm = r.count("material count"), ck_nw = r.count("wall count");
  const uint64_t ck_analytic = r.count("analytic walls"), ck_hooks = r.count("force hook count");
  const uint64_t n = r.count("particle count"), nb = r.count("body count"),
                 nbs = r.count("body sphere count");
  const uint64_t ns = r.count("pair slot count"), nws = r.count("wall slot count");
  if (ck_nm != static_cast<uint64_t>(nm))
    r.fail("from a different case: " + std::to_string(ck_nm) + " materials in the checkpoint, " +
           std::to_string(nm) + " in this System");
  if (ck_nw != static_cast<uint64_t>(nw))
    r.fail("from a different case: " + std::to_string(ck_nw) + " walls in the checkpoint, " +
           std::to_string(nw) +
           " in this System (add the same walls and analytic walls, in the same order, before restoring)");
  if (ck_analytic > 1) r.fail("corrupted data: analytic walls flag");
  if ((ck_analytic == 1) != static_cast<bool>(analytic_))
    r.fail(std::string("from a different case: the checkpoint has ") + (ck_analytic ? "" : "no ") +
           "analytic walls, this System " + (analytic_ ? "has them" : "has none") +
           " (call add_analytic_walls with the run's geometry before restoring)");
  if (ck_hooks != hooks_.size())
    r.fail("from a different case: " + std::to_string(ck_hooks) + " force hooks in the checkpoint, " +
           std::to_string(hooks_.size()) + " in this System (add the same hooks before restoring)");

  r.tag("CASE");
  same.vec3("config.box.lo", cfg_.box.lo), same.vec3("config.box.hi", cfg_.box.hi);
  for (int k = 0; k < 3; ++k)
    same.boolean("config.box.periodic[" + std::to_string(k) + "]", cfg_.box.periodic[k]);
  same.vec3("config.gravity", cfg_.gravity);
  same.f64_unless_operating_point("config.dt", cfg_.dt);
  same.i64("config.model.normal", static_cast<int>(cfg_.model.normal));
  same.i64("config.model.tangential", static_cast<int>(cfg_.model.tangential));
  same.f64("config.model.kappa", cfg_.model.kappa);
  same.i64("config.model.rolling", static_cast<int>(cfg_.model.rolling));
  if (r.version() >= 8)
    same.f64("config.model.loading_factor", cfg_.model.loading_factor);
  else if (cfg_.model.loading_factor != ContactModel::kEdemLoadingFactor)
    same.differ("config.model.loading_factor", ckpt::num(ContactModel::kEdemLoadingFactor),
                ckpt::num(cfg_.model.loading_factor));
  const auto skin = r.pod<double>("config.skin");
  if (!(skin >= 0.0)) r.fail("corrupted data: config.skin");
  if (cfg_.skin != 0.0 && std::memcmp(&skin, &cfg_.skin, sizeof skin) != 0)
    same.differ("config.skin", ckpt::num(skin), ckpt::num(cfg_.skin));
  for (int a = 0; a < nm; ++a) {
    const Material& m = mats_[a];
    const std::string f = "material[" + std::to_string(a) + "].";
    same.str(f + "name", m.name), same.f64(f + "density", m.density);
    same.f64(f + "shear_modulus", m.shear_modulus), same.f64(f + "poisson_ratio", m.poisson_ratio);
    same.f64(f + "yield_strength", m.yield_strength);
  }
  for (int a = 0; a < nm; ++a)
    for (int b = 0; b < nm; ++b) {
      const PairProperties& pp = mats_.pair(a, b);
      const std::string f = "pair(" + std::to_string(a) + ", " + std::to_string(b) + ").";
      same.f64_unless_operating_point(f + "restitution", pp.restitution);
      same.f64_unless_operating_point(f + "friction", pp.friction);
      same.f64_unless_operating_point(f + "rolling_friction", pp.rolling_friction);
    }
  if (analytic_) {
    const auto params = analytic_->parameters();
    if (r.count("analytic walls' parameter count") != params.size())
      r.fail("from a different case: the analytic walls have another number of parameters");
    for (const auto& [name, v] : params) {
      same.str("analytic walls' parameter name", name);
      same.f64_unless_operating_point(name, v);
    }
    std::vector<int> ck_walls;
    r.vec(ck_walls, "analytic walls' partner walls");
    if (ck_walls != analytic_walls_)
      r.fail("from a different case: the analytic walls' partner walls differ");
  }
  for (size_t h = 0; h < hooks_.size(); ++h) same.str("force hook " + std::to_string(h), hooks_[h]->name());
  for (int k = 0; k < nw; ++k) {
    const std::string f = "wall[" + std::to_string(k) + "].";
    same.i64(f + "shape", static_cast<int>(walls_[k].shape));
    same.i64(f + "material", walls_[k].material);
    same.str(f + "name", walls_[k].name);
  }

  // From here on everything goes into a copy; *this changes only when all of it was read and checked.
  System t(*this);
  t.cfg_.skin = skin;

  r.tag("PART");
  Particles& P = t.p_;
  r.vec(P.id, "particles.id", n), r.vec(P.material, "particles.material", n);
  r.vec(P.radius, "particles.radius", n), r.vec(P.mass, "particles.mass", n);
  r.vec(P.inv_mass, "particles.inv_mass", n), r.vec(P.inertia, "particles.inertia", n);
  r.vec(P.inv_inertia, "particles.inv_inertia", n), r.vec(P.x, "particles.x", n),
      r.vec(P.v, "particles.v", n);
  r.vec(P.omega, "particles.omega", n), r.vec(P.force, "particles.force", n);
  r.vec(P.torque, "particles.torque", n), r.vec(P.body, "particles.body", n);
  r.vec(P.external_force, "particles.external_force", n);
  r.vec(t.x0_, "x0 (positions at the last rebuild)", n);

  r.tag("BODY");
  RigidBodies& B = t.bodies_;
  r.vec(B.first_id_, "bodies.first_id", nb), r.vec(B.start_, "bodies.start", nb + 1);
  r.vec(B.offset_, "bodies.offset", nbs), r.vec(B.index_, "bodies.index", nbs);
  r.vec(B.mass_, "bodies.mass", nb), r.vec(B.I_, "bodies.inertia", nb), r.vec(B.x_, "bodies.x", nb);
  r.vec(B.v_, "bodies.v", nb), r.vec(B.wb_, "bodies.omega_body", nb), r.vec(B.F_, "bodies.force", nb);
  r.vec(B.T_, "bodies.torque", nb), r.vec(B.q_, "bodies.q", nb);

  r.tag("PAIR");
  const bool epsd = cfg_.model.rolling == RollingModel::epsd;
  const bool hysteretic = cfg_.model.normal == NormalLaw::hysteretic;
  r.vec(t.pa_, "pair.a", ns), r.vec(t.pb_, "pair.b", ns), r.vec(t.pshift_, "pair.shift", ns);
  r.vec(t.ptouch_, "pair.touch", ns), r.vec(t.pshear_, "pair.shear", ns);
  r.vec(t.proll_, "pair.roll", epsd ? ns : 0, true), r.vec(t.pF_, "pair.F", ns);
  r.vec(t.pTa_, "pair.Ta", ns), r.vec(t.pTb_, "pair.Tb", ns);
  r.vec(t.pdmax_, "pair.dmax", hysteretic ? ns : 0, true), r.vec(t.pun_, "pair.un", ns);
  r.vec(t.puel_, "pair.uel", ns), r.vec(t.pdiss_, "pair.diss", ns);
  r.vec(t.csr_start_, "csr_start"), r.vec(t.csr_entry_, "csr_entry");

  r.tag("WSLT");
  r.vec(t.wp_, "wall_slot.particle", nws), r.vec(t.ww_, "wall_slot.wall", nws),
      r.vec(t.wstart_, "wall_slot.start");
  r.vec(t.wtouch_, "wall_slot.touch", nws), r.vec(t.wsurf_, "wall_slot.surface", nws);
  r.vec(t.wocc_, "wall_slot.occurrence", nws), r.vec(t.wshear_, "wall_slot.shear", nws);
  r.vec(t.wroll_, "wall_slot.roll", nws), r.vec(t.wF_, "wall_slot.F", nws), r.vec(t.wT_, "wall_slot.T", nws);
  r.vec(t.wtq_, "wall_slot.tq", nws), r.vec(t.wdmax_, "wall_slot.dmax", nws),
      r.vec(t.wun_, "wall_slot.un", nws);
  r.vec(t.wuel_, "wall_slot.uel", nws), r.vec(t.wdiss_, "wall_slot.diss", nws),
      r.vec(t.wdelta_, "wall_slot.overlap", nws);

  r.tag("RETD");
  const uint64_t nret = r.count("retired count");
  t.retired_.clear();
  for (uint64_t k = 0; k < nret; ++k) t.retired_.push_back(read_record(r));

  r.tag("WALL");
  for (Wall& W : t.walls_) {
    const Wall fresh = W;
    W.point = read3(r, "wall.point"), W.normal = read3(r, "wall.normal"),
    W.radius = r.pod<double>("wall.radius");
    W.velocity = read3(r, "wall.velocity"), W.omega = read3(r, "wall.omega");
    W.servo = r.boolean("wall.servo"), W.servo_target_force = r.pod<double>("wall.servo_target_force");
    W.servo_vmax = r.pod<double>("wall.servo_vmax"), W.servo_kp = r.pod<double>("wall.servo_kp");
    W.mask.outside_radius = r.pod<double>("wall.mask.outside_radius");
    W.servo_offset_min = r.pod<double>("wall.servo_offset_min");
    W.servo_offset_max = r.pod<double>("wall.servo_offset_max");
    W.mask.max_z = r.pod<double>("wall.mask.max_z");
    if (keep_operating_point) {  // a warm start: this System's motion and servo settings
      W.velocity = fresh.velocity, W.omega = fresh.omega, W.servo = fresh.servo;
      W.servo_target_force = fresh.servo_target_force, W.servo_vmax = fresh.servo_vmax;
      W.servo_kp = fresh.servo_kp;
      W.servo_offset_min = fresh.servo_offset_min, W.servo_offset_max = fresh.servo_offset_max;
    }
  }
  const auto nwu = static_cast<size_t>(nw);
  r.vec(t.wall_point_at_rebuild_, "wall_point_at_rebuild", nwu);
  r.vec(t.wall_force_, "wall_force", nwu), r.vec(t.wall_moment_, "wall_moment", nwu);

  r.tag("ANLY");
  t.analytic_phase_at_rebuild_ = r.pod<double>("analytic_phase_at_rebuild");
  t.analytic_missed_ = r.pod<int64_t>("analytic_missed");
  r.vec(t.pinches_.classes, "pinches.classes", nwu + 1, true);
  r.vec(t.pinches_.axial, "pinches.axial", Pinches::kBins);

  r.tag("HOOK");
  std::vector<std::vector<double>> hook_states(hooks_.size());
  for (size_t h = 0; h < hooks_.size(); ++h) r.vec(hook_states[h], "force hook state");

  r.tag("LEDG");
  EnergyLedger& L = t.ledger_;
  L.kinetic = r.pod<double>("ledger.kinetic"), L.rotational = r.pod<double>("ledger.rotational");
  L.potential = r.pod<double>("ledger.potential"), L.elastic = r.pod<double>("ledger.elastic");
  L.initial_total = r.pod<double>("ledger.initial_total");
  r.vec(L.dissipated, "ledger.dissipated", nwu + 1), r.vec(L.wall_work, "ledger.wall_work", nwu);
  L.hook_work = r.pod<double>("ledger.hook_work"), L.carried_in = r.pod<double>("ledger.carried_in");
  L.carried_out = r.pod<double>("ledger.carried_out");

  r.tag("MISC");
  t.potential_offset_ = r.pod<double>("potential_offset");
  t.dissipated_peak_ = r.pod<double>("dissipated_peak");
  t.touching_pairs_ = r.pod<int64_t>("touching_pairs"), t.rebuilds_ = r.pod<int64_t>("rebuilds");
  t.need_rebuild_ = r.boolean("need_rebuild"), t.ledger_started_ = r.boolean("ledger_started");
  t.time_ = r.pod<double>("time"), t.step_ = r.pod<int64_t>("step");
  r.vec(t.pending_removal_, "pending_removal");

  r.tag("END ");
  r.finish();

  // Structure: every index the stepping code follows must be in range.
  auto bad = [&](const std::string& what) { r.fail("corrupted data: " + what); };
  const auto ni = static_cast<int>(n);
  for (size_t i = 0; i < n; ++i) {
    if (P.id[i] < 0) bad("negative particle id");
    if (P.material[i] < 0 || P.material[i] >= nm) bad("particle material out of range");
    if (P.body[i] < -1 || P.body[i] >= static_cast<int>(nb)) bad("particle body out of range");
  }
  if (B.start_.front() != 0 || static_cast<uint64_t>(B.start_.back()) != nbs) bad("bodies.start");
  for (size_t b = 0; b < nb; ++b) {
    if (B.start_[b + 1] <= B.start_[b]) bad("bodies.start");
    for (int k = B.start_[b]; k < B.start_[b + 1]; ++k) {
      const int s = B.index_[k];
      if (s < -1 || s >= ni || (s >= 0 && P.body[s] != static_cast<int>(b)) || (s < 0 && t.ledger_started_))
        bad("bodies.index");
    }
  }
  {  // remove_body queues all spheres of a body, remove_particle none of one
    std::vector<long long> pend = t.pending_removal_;
    std::sort(pend.begin(), pend.end());
    for (size_t b = 0; b < nb; ++b) {
      int queued = 0;
      for (int k = B.start_[b]; k < B.start_[b + 1]; ++k)
        queued += std::binary_search(pend.begin(), pend.end(), B.first_id_[b] + (k - B.start_[b]));
      if (queued != 0 && queued != B.start_[b + 1] - B.start_[b]) bad("body partly pending removal");
    }
  }
  for (size_t s = 0; s < ns; ++s)
    if (t.pa_[s] < 0 || t.pa_[s] >= ni || t.pb_[s] < 0 || t.pb_[s] >= ni || t.pshift_[s] >= kShiftCodes)
      bad("pair slot out of range");
  // CSR indexes: of the particles at the last rebuild (more were added since only if a rebuild is due)
  if (!valid_starts(t.csr_start_, n + 1, t.csr_entry_.size()) || t.csr_entry_.size() != 2 * ns ||
      (t.csr_start_.size() != n + 1 && !t.need_rebuild_))
    bad("csr_start");
  for (int e : t.csr_entry_)
    if (e < 0 || static_cast<uint64_t>(e) >= 2 * ns) bad("csr_entry");
  if (!valid_starts(t.wstart_, n + 1, nws) || (t.wstart_.size() != n + 1 && !t.need_rebuild_))
    bad("wall_slot.start");
  for (size_t p = 0; p + 1 < t.wstart_.size(); ++p)
    for (int s = t.wstart_[p]; s < t.wstart_[p + 1]; ++s)
      if (t.wp_[s] != static_cast<int>(p)) bad("wall slots not sorted by particle");
  for (size_t s = 0; s < nws; ++s) {
    if (t.wp_[s] < 0 || t.wp_[s] >= ni || t.ww_[s] < 0 || t.ww_[s] >= nw) bad("wall slot out of range");
    if (t.wsurf_[s] != kNoSurface && (!analytic_ || t.wsurf_[s] >= analytic_->surface_count()))
      bad("wall slot surface");
  }

  for (size_t h = 0; h < hooks_.size(); ++h)
    if (hook_states[h].size() != hooks_[h]->state().size())
      r.fail("corrupted data: the state of force hook " + hooks_[h]->name() + " has the wrong size");
  *this = std::move(t);
  reset_wall_budgets();  // the next wall pass queries every sphere in full
  for (size_t h = 0; h < hooks_.size(); ++h) hooks_[h]->set_state(hook_states[h]);
}

}  // namespace gt::dem
