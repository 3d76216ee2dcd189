// SPDX-License-Identifier: MIT
// System's force pass: pass 1 per contact slot (pair pass, wall pass), pass 2 per particle (gather, force
// hooks, second half kick), then the deterministic reductions of the ledger (system.hpp has the scheme;
// contact_laws.hpp the force laws; system_internal.hpp the ledger routines both contact passes share).
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <type_traits>

#include "contact_laws.hpp"
#include "granutherm/dem/system.hpp"
#include "system_internal.hpp"

namespace gt::dem {

using namespace detail;

ForcePass System::force_pass_constants() const {
  ForcePass fp;
  fp.setup = !ledger_started_;
  fp.dt = cfg_.dt;
  fp.half = fp.setup ? 0.0 : 0.5 * cfg_.dt;
  fp.law = {.kappa = cfg_.model.kappa, .hdt = fp.setup ? 0.0 : cfg_.dt, .dt = cfg_.dt};
  fp.ovl = cfg_.guards.max_overlap_fraction;
  fp.pinch = cfg_.guards.pinch_overlap_fraction;
  fp.watch = std::min(fp.pinch, fp.ovl);
  fp.g = cfg_.gravity;
  const int nw = num_walls();
  fp.L = {.ncls = 1 + nw, .nwalls = nw, .nhooks = static_cast<int>(hooks_.size())};
  fp.phase = analytic_phase();
  fp.avx2 = simd_path() == SimdPath::avx2;  // chosen here, before the threads start
  if (analytic_) {
    fp.groups = analytic_->group_count();
    if (std::isfinite(analytic_phase_last_))
      fp.surface_move = analytic_->displacement(fp.phase, analytic_phase_last_);
  }
  return fp;
}

ForceHookView System::force_hook_view(const ForcePass& fp) {
  return {.spheres = static_cast<int>(p_.size()),
          .x = p_.x.data(),
          .v = p_.v.data(),
          .mass = p_.mass.data(),
          .body = p_.body.data(),
          .force = p_.force.data(),
          .external_force = p_.external_force.data(),
          .bodies = &bodies_,
          .dt = fp.dt,
          .setup = fp.setup};
}

// ---- pass 1a, the pair pass: system_pairs.cpp

// The surface groups of sphere p to query in this pass: those whose gap bound, less this step's motion of
// the sphere (|v| dt at the mid-step velocity) and of the surfaces, is no longer > 0. G = fp.groups.
uint32_t System::query_groups(const ForcePass& fp, int p, double* budget) const {
  const Vec3 v = p_.v[p];
  const double move = fp.dt * std::sqrt(dot(v, v)) + fp.surface_move;
  uint32_t asked = 0;
  for (int g = 0; g < fp.groups; ++g) {
    budget[g] -= move;
    if (!(budget[g] > 0.0)) asked |= 1u << g;
  }
  return asked;
}

// New gap bounds of the groups just queried: the smallest gap of their results, or the skin where a group
// reported nothing (the query reports every surface within the skin); less a margin for round-off.
void System::set_wall_budgets(const ForcePass& fp, const SurfaceHits& hits, uint32_t asked,
                              double* budget) const {
  constexpr double kMargin = 1e-9;  // relative to the skin: far above the query's round-off
  double low[AnalyticWalls::kMaxGroups];
  for (int g = 0; g < fp.groups; ++g) low[g] = cfg_.skin;
  for (int k = 0; k < hits.size; ++k) {
    const int g = group_of_[hits.items[k].surface];
    low[g] = std::min(low[g], hits.items[k].gap);
  }
  for (int g = 0; g < fp.groups; ++g)
    if (asked >> g & 1u) budget[g] = low[g] - kMargin * cfg_.skin;
}

// ---- pass 1b: granule-wall slots [s0, s1)
template <class Law>
void System::wall_pass(const ForcePass& fp, size_t s0, size_t s1, ThreadSums& ts) {
  const double dt = fp.dt;
  const int nm = mats_.size();
  const AccLayout& L = fp.L;
  double* __restrict A = ts.A;
  const Vec3* __restrict X = p_.x.data();
  const Vec3* __restrict V = p_.v.data();
  const Vec3* __restrict W = p_.omega.data();
  const double* __restrict R = p_.radius.data();
  const double* __restrict M = p_.mass.data();
  const double* __restrict II = p_.inv_inertia.data();
  const int* __restrict MAT = p_.material.data();
  const uint8_t* __restrict WSF = wsurf_.data();
  const uint8_t* __restrict WOC = wocc_.data();
  const int* __restrict wstart = wstart_.data();
  ContactState st;
  SurfaceHits hits;
  int queried = -1;    // particle whose analytic-wall query is in hits (slots are sorted by particle)
  uint32_t asked = 0;  // the surface groups that query asked for
  double* __restrict budget = wall_budget_.data();
  for (size_t s = s0; s < s1; ++s) {
    const int p = wp_[s], w = ww_[s];
    const Wall& WL = walls_[w];
    // 1. distance and normal
    double dist;
    Vec3 en;
    if (WSF[s] != kNoSurface) {
      // analytic slot: one exact query per particle at the current phase (within the skin, so a separating
      // contact still finds its surface and normal), for the surface groups that may be within reach:
      // a group whose gap bound is still > 0 after this step's motion is not touching and was not (its slots
      // would only `continue` below), so it is left out of the query
      if (p != queried) {
        queried = p;
        asked = query_groups(fp, p, budget + static_cast<size_t>(p) * AnalyticWalls::kMaxGroups);
        if (asked) {
          analytic_->query_groups(X[p], R[p], fp.phase, cfg_.skin, asked, hits);
          set_wall_budgets(fp, hits, asked, budget + static_cast<size_t>(p) * AnalyticWalls::kMaxGroups);
        } else {
          hits.size = 0;
        }
        // the first analytic slot of p checks that every touching result has a slot
        if (s == static_cast<size_t>(wstart[p]) || WSF[s - 1] == kNoSurface) {
          std::array<uint8_t, AnalyticWalls::kMaxSurfaces> seen{};
          for (int k = 0; k < hits.size; ++k) {
            const uint8_t sf = hits.items[k].surface, oc = seen[sf]++;
            if (!(hits.items[k].gap < 0.0)) continue;
            bool has = false;
            for (int e = static_cast<int>(s); e < wstart[p + 1] && !has; ++e)
              has = WSF[e] == sf && WOC[e] == oc;
            if (!has) ++ts.missed;
          }
        }
      }
      if (!(asked >> group_of_[WSF[s]] & 1u)) continue;  // far: no contact, none before (wtouch_ 0)
      const int k = find_surface(hits, WSF[s], WOC[s]);
      if (k >= 0) {
        dist = hits.items[k].distance;
        en = hits.items[k].normal;
      } else if (!wtouch_[s]) {  // not within the skin, and no contact to end
        continue;
      } else {  // left the skin or the surface's region: separated; normal of the last force
        dist = std::numeric_limits<double>::infinity();
        const double fm = norm(wF_[s]);
        en = fm > 0 ? (1.0 / fm) * wF_[s] : Vec3{0, 0, 1};
      }
    } else if (WL.shape == Wall::Shape::plane) {
      dist = plane_distance(WL, X[p]);
      en = WL.normal;
    } else {
      const Vec3 rel = X[p] - WL.point;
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
      // 2. separated: the last half of the work, then forget the history (keep the dissipation)
      const Vec3 c = X[p] - R[p] * en;
      const Vec3 vw = WL.velocity + cross(WL.omega, c - WL.point);
      const Vec3 Fp = wF_[s];
      const Vec3 vr = V[p] - vw, wrel = W[p] - WL.omega;
      const double Wp = 0.5 * dt * (dot(Fp, V[p]) + dot(wT_[s], W[p]));
      const double Wd = 0.5 * dt * (dot(Fp, vw) + dot(wroll_[s], WL.omega));
      const ContactDissipation D = separated(dt, Wp - Wd, Fp, en, vr, wroll_[s], wrel, wun_[s], wuel_[s]);
      if (!fp.setup) {
        A[L.diss(cls, Law::kNormalMechanism)] += D.normal;
        A[L.diss(cls, kTangentialSlip)] += D.tangential;
        A[L.diss(cls, kRolling)] += D.rolling;
        A[L.drive(w)] += Wd;
        wdiss_[s] += D.total();
      }
      wtouch_[s] = 0, wshear_[s] = {}, wroll_[s] = {}, wF_[s] = {}, wT_[s] = {}, wtq_[s] = {};
      wdmax_[s] = 0.0, wun_[s] = 0.0, wuel_[s] = 0.0, wdelta_[s] = 0.0;
      continue;
    }
    // 3. touching: the contact law against the wall surface moving at vw
    const bool pinched =
        delta > fp.watch * R[p] && ts.watch_overlap(fp, delta, R[p], cls, static_cast<long long>(s), p, -1);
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
    const ContactOut o = Law::eval(in, pconst_[MAT[p] * nm + WL.material], fp.law, st);
    const Vec3 F = o.fn * en + o.ft;
    const Vec3 Tp = -in.cri * cross(en, o.ft) + o.mroll;
    const Vec3 tq = cross(c, -F) - o.mroll;
    // 4. ledger: the wall's drive work Wd and the work on the granule Wp
    if (!fp.setup) {
      const Vec3 wrel = in.wa - in.wb;
      const double Wp = 0.5 * dt * (dot(wF_[s] + F, V[p]) + dot(wT_[s] + Tp, W[p]));
      const double Wd = 0.5 * dt * (dot(wF_[s] + F, vw) + dot(wroll_[s] + o.mroll, WL.omega));
      const ContactDissipation D = touched(dt, Wp - Wd, wF_[s], o.fn, en, in.vr, wroll_[s] + o.mroll, wrel,
                                           o.un, o.ut, o.ur, wun_[s], wuel_[s], o.ur_old);
      A[L.diss(cls, Law::kNormalMechanism)] += D.normal;
      A[L.diss(cls, kDamping)] += o.tangential_damping;
      A[L.diss(cls, kTangentialSlip)] += D.tangential - o.tangential_damping;
      A[L.diss(cls, kRolling)] += D.rolling;
      A[L.drive(w)] += Wd;
      wdiss_[s] += D.total();
      if (pinched) A[L.pinch(cls)] += D.total();
    }
    wuel_[s] = o.un + o.ut + o.ur;
    A[L.elastic()] += wuel_[s];
    // 5. the new state of the slot
    wun_[s] = o.un;
    wshear_[s] = st.shear, wroll_[s] = o.mroll, wdmax_[s] = st.dmax;
    wF_[s] = F, wT_[s] = Tp, wtq_[s] = tq, wtouch_[s] = 1, wdelta_[s] = delta;
  }
}

// ---- pass 2a: each particle's contact forces and torques, summed in slot order (the same bits for any
// thread count), plus gravity on the free spheres
void System::gather(int p0, int p1) {
  const Vec3 g = cfg_.gravity;
  const double* __restrict M = p_.mass.data();
  const int* __restrict BD = p_.body.data();
  const Vec3* __restrict pF = pF_.data();
  const Vec3* __restrict pTa = pTa_.data();
  const Vec3* __restrict pTb = pTb_.data();
  const int* __restrict csr_start = csr_start_.data();
  const int* __restrict csr_entry = csr_entry_.data();
  const int* __restrict wstart = wstart_.data();
  const Vec3* __restrict wF = wF_.data();
  const Vec3* __restrict wT = wT_.data();
  Vec3* __restrict FO = p_.force.data();
  Vec3* __restrict TO = p_.torque.data();
  for (int p = p0; p < p1; ++p) {
    Vec3 F = BD[p] < 0 ? M[p] * g : Vec3{}, Tq{};
    for (int e = csr_start[p]; e < csr_start[p + 1]; ++e) {
      const int code = csr_entry[e];
      const int s = code >> 1;
      if (code & 1) {
        F -= pF[s];
        Tq += pTb[s];
      } else {
        F += pF[s];
        Tq += pTa[s];
      }
    }
    for (int e = wstart[p]; e < wstart[p + 1]; ++e) {
      F += wF[e];
      Tq += wT[e];
    }
    FO[p] = F;
    TO[p] = Tq;
  }
}

// ---- pass 2c: second half kick of the free spheres [p0, p1) and their energies
void System::kick(const ForcePass& fp, int p0, int p1, ThreadSums& ts) {
  const AccLayout& L = fp.L;
  double* __restrict A = ts.A;
  const Vec3* __restrict X = p_.x.data();
  Vec3* __restrict V = p_.v.data();
  Vec3* __restrict W = p_.omega.data();
  const double* __restrict M = p_.mass.data();
  const double* __restrict IM = p_.inv_mass.data();
  const double* __restrict II = p_.inv_inertia.data();
  const double* __restrict IN = p_.inertia.data();
  const int* __restrict BD = p_.body.data();
  const Vec3* __restrict FO = p_.force.data();
  const Vec3* __restrict TO = p_.torque.data();
  for (int p = p0; p < p1; ++p) {
    if (BD[p] >= 0) continue;  // body sphere: RigidBodies::finish kicks the body
    const Vec3 v = V[p] + (fp.half * IM[p]) * FO[p];
    const Vec3 w = W[p] + (fp.half * II[p]) * TO[p];
    V[p] = v;
    W[p] = w;
    A[L.kinetic()] += 0.5 * M[p] * dot(v, v);
    A[L.rotational()] += 0.5 * IN[p] * dot(w, w);
    A[L.potential()] -= M[p] * dot(fp.g, X[p]);
    if (!std::isfinite(v.x + v.y + v.z + w.x + w.y + w.z)) ts.fail(FailureKind::not_finite, p, p, -1, 0.0);
  }
}

// The work blocks of a force pass for T threads: their counts, the wall blocks' first slots (on a
// particle boundary, so that no particle's analytic query is made twice), and each thread's first pair and
// wall block, from its range of particle blocks in contact_balance_ (prepared here, with
// particle_balance_).
ForceBlocks System::force_blocks(int T) {
  const int n = static_cast<int>(p_.size());
  const size_t ns = pa_.size(), nws = wp_.size();
  ForceBlocks B;
  B.pair = static_cast<int>((ns + kPairBlock - 1) / kPairBlock);
  B.wall = static_cast<int>((nws + kWallBlock - 1) / kWallBlock);
  B.particle = (n + kParticleBlock - 1) / kParticleBlock;
  B.wall_start.assign(static_cast<size_t>(B.wall) + 1, nws);
  for (int b = 0; b < B.wall; ++b) {
    const auto first = std::lower_bound(wstart_.begin(), wstart_.end(), static_cast<int>(b * kWallBlock));
    B.wall_start[b] = first == wstart_.end() ? nws : static_cast<size_t>(*first);
  }
  contact_balance_.prepare(T, B.particle);
  particle_balance_.prepare(T, B.particle);
  B.pair_cut.assign(static_cast<size_t>(T) + 1, B.pair);
  B.wall_cut.assign(static_cast<size_t>(T) + 1, B.wall);
  for (int v = 1; v < T; ++v) {
    const int p = std::min(n, contact_balance_.begin(v) * kParticleBlock);
    // pair slots are in the order of their lower particle index (binary search); wall slots in particle
    // order
    size_t lo = 0, hi = ns;
    while (lo < hi) {
      const size_t mid = (lo + hi) / 2;
      if (std::min(pa_[mid], pb_[mid]) < p)
        lo = mid + 1;
      else
        hi = mid;
    }
    B.pair_cut[v] = static_cast<int>((lo + kPairBlock / 2) / kPairBlock);
    const size_t ws = p < n && static_cast<size_t>(p) < wstart_.size() ? wstart_[p] : nws;
    B.wall_cut[v] = static_cast<int>(std::lower_bound(B.wall_start.begin(), B.wall_start.end() - 1, ws) -
                                     B.wall_start.begin());
  }
  B.pair_cut[0] = B.wall_cut[0] = 0;
  for (int v = 1; v <= T; ++v) {
    B.pair_cut[v] = std::max(B.pair_cut[v], B.pair_cut[v - 1]);
    B.wall_cut[v] = std::max(B.wall_cut[v], B.wall_cut[v - 1]);
  }
  return B;
}

template <NormalLaw NL, TangentialStiffness TS, RollingModel RM>
void System::compute_forces_t() {
  using Law = ContactLaw<NL, TS, RM>;
  const ForcePass fp = force_pass_constants();
  const int nt = omp_get_max_threads();
  const int n = static_cast<int>(p_.size());
  const size_t ns = pa_.size();
  std::vector<ThreadSums> threads(static_cast<size_t>(nt));
  // the analytic walls' gap bounds (zero: query in full after a rebuild or restore)
  if (analytic_ && wall_budget_.size() != static_cast<size_t>(n) * AnalyticWalls::kMaxGroups)
    wall_budget_.assign(static_cast<size_t>(n) * AnalyticWalls::kMaxGroups, 0.0);
  analytic_phase_last_ = fp.phase;
  // force hooks: what they need of all granules (serial sums: the same bits for any thread count)
  const ForceHookView hv = force_hook_view(fp);
  for (const auto& h : hooks_) h->prepare(hv);
  // the profile's laps (step_profile.hpp; thread 0's inside the region), not in the setup pass
  StepProfile* const prof = fp.setup ? nullptr : profile_;
  lap(prof, &StepProfile::setup);
  // Each thread takes a contiguous range of particle blocks, balanced by the last passes' times
  // (block_balance.hpp): for the contacts, the pair and wall blocks of the particles in its range of
  // contact_balance_; then, for the gather and kick, its range of particle_balance_ (the same one the drift
  // of the next step takes). The blocks' sums do not depend on which thread did them.
  const int T = std::min(nt, n > kParallelMin ? step_threads_ : 1);
  const ForceBlocks B = force_blocks(T);
  const std::vector<size_t>& wall_start = B.wall_start;
  const std::vector<int>&pair_cut = B.pair_cut, &wall_cut = B.wall_cut;
  const size_t stride = static_cast<size_t>(fp.L.stride());
  // each block zeroes its own sums (on its thread); the buffer grows at a rebuild now and then
  if (block_sums_.size() < static_cast<size_t>(B.total()) * stride)
    block_sums_.resize(static_cast<size_t>(B.total()) * stride);
  double* const acc = block_sums_.data();
  auto sums_of = [&](int block) {
    double* a = acc + static_cast<size_t>(block) * stride;
    std::fill(a, a + stride, 0.0);
    return a;
  };
#pragma omp parallel num_threads(T)
  {
    const int t = omp_get_thread_num(), team = omp_get_num_threads();
    StepProfile* const tprof = t == 0 ? prof : nullptr;
    ThreadSums& ts = threads[static_cast<size_t>(t)];
    std::vector<double> busy(static_cast<size_t>(T), 0.0);  // contacts' time of each range
    // 1. contacts: pair slots, then wall slots (range v of T; a team smaller than asked does them all)
    for (int v = t; v < T; v += team) {
      const double t0 = omp_get_wtime();
      for (int b = pair_cut[v]; b < pair_cut[v + 1]; ++b) {
        ts.A = sums_of(b);
        pair_pass<Law>(fp, b * kPairBlock, std::min(ns, (b + 1) * kPairBlock), ts);
      }
      busy[v] += omp_get_wtime() - t0;
    }
    lap(tprof, &StepProfile::pair);
    for (int v = t; v < T; v += team) {
      const double t0 = omp_get_wtime();
      for (int b = wall_cut[v]; b < wall_cut[v + 1]; ++b) {
        ts.A = sums_of(B.pair + b);
        wall_pass<Law>(fp, wall_start[b], wall_start[b + 1], ts);
      }
      busy[v] += omp_get_wtime() - t0;
      contact_balance_.record(v, busy[v]);
    }
    lap(tprof, &StepProfile::wall);
#pragma omp barrier
    lap(tprof, &StepProfile::barrier);
    // 2. the particles: gather, force hooks, second half kick; the last range also sums the walls' forces
    // and moments (in slot order; the balance counts it)
    for (int v = t; v < T; v += team) {
      const double t0 = omp_get_wtime();
      for (int b = particle_balance_.begin(v); b < particle_balance_.end(v); ++b) {
        ts.A = sums_of(B.pair + B.wall + b);
        const int p0 = b * kParticleBlock, p1 = std::min(n, (b + 1) * kParticleBlock);
        gather(p0, p1);
        lap(tprof, &StepProfile::gather);
        for (size_t h = 0; h < hooks_.size(); ++h)
          hooks_[h]->apply(hv, p0, p1, ts.A + fp.L.hook(static_cast<int>(h)));
        lap(tprof, &StepProfile::hooks);
        kick(fp, p0, p1, ts);
        lap(tprof, &StepProfile::kick);
      }
      if (v == T - 1) wall_forces();
      particle_balance_.record(v, omp_get_wtime() - t0);
    }
  }
  lap(prof, &StepProfile::join);
  contact_balance_.rebalance();
  particle_balance_.rebalance();
  finish_force_pass(fp, B, threads, hv);
  lap(prof, &StepProfile::finish);
}

// Failures, pinches and missed contacts (system_guards.cpp); the ledger's sums reduced over the blocks in
// order.
void System::finish_force_pass(const ForcePass& fp, const ForceBlocks& blocks,
                               const std::vector<ThreadSums>& threads, const ForceHookView& hv) {
  report_failures(threads);
  for (const ThreadSums& t : threads)
    if (t.missed > 0) analytic_missed_ += t.missed, need_rebuild_ = true;

  // deterministic reductions: the blocks in order (the same bits at any thread count)
  const AccLayout& L = fp.L;
  const int nw = num_walls();
  const size_t stride = static_cast<size_t>(L.stride());
  std::vector<double> sum(stride, 0.0);
  // each kind of block adds only the terms it writes (the others hold zeros: the same sums)
  auto add = [&](int b0, int b1, int k0, int k1) {
    for (int b = b0; b < b1; ++b)
      for (int k = k0; k < k1; ++k) sum[k] += block_sums_[static_cast<size_t>(b) * stride + k];
  };
  const int pb = blocks.pair, wb = pb + blocks.wall, nb = wb + blocks.particle, M = kNumMechanisms;
  for (int b = 0; b < nb; ++b) {
    if (b < pb) {  // pair blocks: class 0's dissipation, the elastic energy, the touching count
      add(b, b + 1, L.diss(0, 0), L.diss(0, 0) + M);
      add(b, b + 1, L.elastic(), L.elastic() + 1);
      add(b, b + 1, L.touching(), L.touching() + 1);
      add(b, b + 1, L.pinch(0), L.pinch(1));
    } else if (b < wb) {  // wall blocks: the walls' dissipation and drive work, the elastic energy
      add(b, b + 1, L.diss(1, 0), L.diss(L.ncls, 0));
      add(b, b + 1, L.drive(0), L.drive(nw));
      add(b, b + 1, L.elastic(), L.elastic() + 1);
      add(b, b + 1, L.pinch(1), L.pinch(L.ncls));
    } else {  // particle blocks: the energies of the kick, the force hooks' sums
      add(b, b + 1, L.kinetic(), L.potential() + 1);
      add(b, b + 1, L.hook(0), L.hook(L.nhooks));
    }
  }
  for (int c = 0; c < L.ncls; ++c)
    for (int m = 0; m < kNumMechanisms; ++m) ledger_.dissipated[c][m] += sum[L.diss(c, m)];
  for (int w = 0; w < nw; ++w) ledger_.wall_work[w] += sum[L.drive(w)];
  ledger_.elastic = sum[L.elastic()];
  ledger_.kinetic = sum[L.kinetic()];
  ledger_.rotational = sum[L.rotational()];
  ledger_.potential = sum[L.potential()] + potential_offset_;
  for (size_t h = 0; h < hooks_.size(); ++h)
    hooks_[h]->finish(hv, sum.data() + L.hook(static_cast<int>(h)), ledger_.hook_work);
  touching_pairs_ = static_cast<long long>(sum[L.touching()]);
  record_pinches(fp, threads, sum.data() + L.pinch(0));
}

// Each wall's force and moment from its contacts, summed in slot order (a slot that does not touch holds a
// zero force and moment: leaving it out changes no value, at most the sign of a sum that is zero).
void System::wall_forces() {
  for (int w = 0; w < num_walls(); ++w) wall_force_[w] = {}, wall_moment_[w] = {};
  const uint8_t* __restrict touch = wtouch_.data();
  for (size_t s = 0; s < wp_.size(); ++s) {
    if (!touch[s]) continue;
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
    const BodyEnergies e = bodies_.finish(p_, setup ? 0.0 : 0.5 * cfg_.dt, cfg_.gravity, !hooks_.empty());
    ledger_.kinetic += e.kinetic, ledger_.rotational += e.rotational, ledger_.potential += e.potential;
    if (!std::isfinite(e.kinetic + e.rotational + e.potential))
      fail("NaN or infinite velocity of a rigid body", -1, "",
           "time step too large (dt = " + std::to_string(cfg_.dt) + " s) or invalid body mass/inertia");
  }
  if (setup) ledger_.initial_total = ledger_.total();
  if (!setup) check_energy(), lap(profile_, &StepProfile::bodies);
}

}  // namespace gt::dem
