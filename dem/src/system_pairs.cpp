// SPDX-License-Identifier: MIT
// System's pair pass (pass 1a of the force pass, system_forces.cpp), one block of kPairBlock slots at a time:
//   1. the separation test of every slot of the block (r^2 against (R_a + R_b)^2), into block scratch;
//   2. the touching slots' list, and the list of the slots that touch or just separated, in slot order;
//   3. in chunks of kLanes touching contacts: gather their inputs into structure-of-arrays scratch, run the
//      contact law, forces, torques and per-contact ledger over the lanes (`#pragma omp simd`, no branch:
//      contact_laws.hpp), scatter the new slot state;
//   4. in slot order: the separated slots (rare, scalar), the overlap watch, and the block's ledger sums.
// Every contact has the same operations in the same order as a scalar pass would, and the sums are added in
// slot order, so the results have the same bits as the scalar pass (and at any thread count). The lane
// kernel has an SSE2 and an AVX2 build (chosen at run time, set_simd_path); this file is compiled with
// -ffp-contract=off and neither build uses FMA, so both give the same bits.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <string_view>

#include "contact_laws.hpp"
#include "granutherm/dem/system.hpp"
#include "system_internal.hpp"

namespace gt::dem {

using namespace detail;

namespace {

constexpr int kLanes = 64;  // touching contacts per gather / kernel / scatter chunk (scratch in L1)

// The inputs and outputs of one chunk of touching contacts, one array per component.
struct alignas(64) PairLanes {
  // inputs: separation d = x_a - x_b (less the periodic shift) and r^2, partners' radii, masses, 1/I,
  // relative velocity v_a - v_b, angular velocities; the slot state before the step
  double dx[kLanes], dy[kLanes], dz[kLanes], r2[kLanes];
  double ra[kLanes], rb[kLanes], ma[kLanes], mb[kLanes], ia[kLanes], ib[kLanes];
  double vx[kLanes], vy[kLanes], vz[kLanes];
  double wax[kLanes], way[kLanes], waz[kLanes], wbx[kLanes], wby[kLanes], wbz[kLanes];
  // state in and out: shear, rolling moment (EPSD), d_max (hysteretic), force, torques, u_n, u_el
  double sx[kLanes], sy[kLanes], sz[kLanes], mx[kLanes], my[kLanes], mz[kLanes], dmax[kLanes];
  double fx[kLanes], fy[kLanes], fz[kLanes];
  double tax[kLanes], tay[kLanes], taz[kLanes], tbx[kLanes], tby[kLanes], tbz[kLanes];
  double un[kLanes], uel[kLanes];
  // material pair parameters (gathered only where there is more than one material)
  double estar[kLanes], gstar[kLanes], beta[kLanes], ct[kLanes], mu[kLanes], mur[kLanes], ky[kLanes];
  double inv_e2[kLanes];
};

// What the ordered pass (step 4) needs of each touching contact of a block, by its place in the list.
struct PairLedger {
  double dn[kPairBlock], dslip[kPairBlock], droll[kPairBlock], damp[kPairBlock], dtot[kPairBlock];
  double el[kPairBlock], delta[kPairBlock], watch[kPairBlock];
};

// The contact law, force, torques and ledger terms of lanes [0, n) of L; results into L (state) and into
// G[base + k] (ledger). Uniform: one material pair (P), else L's gathered parameters.
template <class Law, bool Uniform>
__attribute__((always_inline)) inline void pair_lanes(PairLanes& __restrict L, PairLedger& __restrict G,
                                                      int base, int n, const PairParams& P,
                                                      const StepParams& law, double dt, double watch) {
  constexpr RollingModel RM = Law::kRolling;
  constexpr bool hysteretic = Law::kNormal == NormalLaw::hysteretic;
  double* __restrict gdn = G.dn + base;
  double* __restrict gslip = G.dslip + base;
  double* __restrict groll = G.droll + base;
  double* __restrict gdamp = G.damp + base;
  double* __restrict gtot = G.dtot + base;
  double* __restrict gel = G.el + base;
  double* __restrict gdelta = G.delta + base;
  double* __restrict gwatch = G.watch + base;
#pragma GCC ivdep
  for (int k = 0; k < n; ++k) {
    const double r = std::sqrt(L.r2[k]);
    const Vec3 en = (1.0 / r) * Vec3{L.dx[k], L.dy[k], L.dz[k]};
    const double ra = L.ra[k], rb = L.rb[k];
    const double rs = ra + rb;
    const double delta = rs - r;
    ContactIn in;
    in.en = en, in.delta = delta, in.vr = {L.vx[k], L.vy[k], L.vz[k]};
    in.cri = ra - 0.5 * delta, in.crj = rb - 0.5 * delta;
    in.wa = {L.wax[k], L.way[k], L.waz[k]}, in.wb = {L.wbx[k], L.wby[k], L.wbz[k]};
    in.rstar = ra * rb / rs;
    in.mstar = L.ma[k] * L.mb[k] / (L.ma[k] + L.mb[k]);
    in.inv_i = L.ia[k] + L.ib[k];
    ContactState st;
    st.shear = {L.sx[k], L.sy[k], L.sz[k]};
    st.roll = RM == RollingModel::epsd ? Vec3{L.mx[k], L.my[k], L.mz[k]} : Vec3{};
    st.dmax = hysteretic ? L.dmax[k] : 0.0;
    PairParams pp;
    if constexpr (Uniform) {
      pp = P;
    } else {
      pp = {L.estar[k], L.gstar[k], L.beta[k], L.ct[k], L.mu[k], L.mur[k], L.ky[k], L.inv_e2[k]};
    }
    const ContactOut o = Law::eval(in, pp, law, st);
    const Vec3 tq = cross(en, o.ft);
    const Vec3 F = o.fn * en + o.ft;
    const Vec3 Ta = -in.cri * tq + o.mroll, Tb = -in.crj * tq - o.mroll;
    // ledger: trapezoid work of this contact on its partners, minus the change of stored energy; the
    // previous rolling moment on a: EPSD stores it; CDT recovers it from the stored torques,
    // T_a = -c_a t + M, T_b = -c_b t - M  =>  M = (c_b T_a - c_a T_b)/(c_a + c_b), with this step's lever
    // arms (exact total dissipation; only the rolling/slip split carries an O(dt) error for CDT)
    const Vec3 Fo{L.fx[k], L.fy[k], L.fz[k]};
    const Vec3 Tao{L.tax[k], L.tay[k], L.taz[k]}, Tbo{L.tbx[k], L.tby[k], L.tbz[k]};
    Vec3 roll_old{};
    if constexpr (RM == RollingModel::epsd) roll_old = st.roll;
    if constexpr (RM == RollingModel::cdt)
      roll_old = (1.0 / (in.cri + in.crj)) * (in.crj * Tao - in.cri * Tbo);
    const Vec3 wrel = in.wa - in.wb;
    const double Wt = 0.5 * dt * (dot(Fo + F, in.vr) + dot(Tao + Ta, in.wa) + dot(Tbo + Tb, in.wb));
    const ContactDissipation D = touched(dt, Wt, Fo, o.fn, en, in.vr, roll_old + o.mroll, wrel, o.un, o.ut,
                                         o.ur, L.un[k], L.uel[k], o.ur_old);
    gdn[k] = D.normal;
    gdamp[k] = o.tangential_damping;
    gslip[k] = D.tangential - o.tangential_damping;
    groll[k] = D.rolling;
    gtot[k] = D.total();
    gel[k] = o.un + o.ut + o.ur;
    gdelta[k] = delta;
    gwatch[k] = delta > watch * (rb < ra ? rb : ra) ? 1.0 : 0.0;
    // the new state of the slot
    L.un[k] = o.un;
    L.uel[k] = o.un + o.ut + o.ur;
    L.sx[k] = st.shear.x, L.sy[k] = st.shear.y, L.sz[k] = st.shear.z;
    if constexpr (RM == RollingModel::epsd) L.mx[k] = o.mroll.x, L.my[k] = o.mroll.y, L.mz[k] = o.mroll.z;
    if constexpr (hysteretic) L.dmax[k] = st.dmax;
    L.fx[k] = F.x, L.fy[k] = F.y, L.fz[k] = F.z;
    L.tax[k] = Ta.x, L.tay[k] = Ta.y, L.taz[k] = Ta.z;
    L.tbx[k] = Tb.x, L.tby[k] = Tb.y, L.tbz[k] = Tb.z;
  }
}

template <class Law, bool Uniform>
void pair_lanes_sse2(PairLanes& L, PairLedger& G, int base, int n, const PairParams& P, const StepParams& law,
                     double dt, double watch) {
  pair_lanes<Law, Uniform>(L, G, base, n, P, law, dt, watch);
}

template <class Law, bool Uniform>
__attribute__((target("avx2"))) void pair_lanes_avx2(PairLanes& L, PairLedger& G, int base, int n,
                                                     const PairParams& P, const StepParams& law, double dt,
                                                     double watch) {
  pair_lanes<Law, Uniform>(L, G, base, n, P, law, dt, watch);
}

// 0: not chosen yet, else 1 + SimdPath
std::atomic<int> g_simd_path{0};

bool cpu_has_avx2() {
  __builtin_cpu_init();
  return __builtin_cpu_supports("avx2");
}

}  // namespace

// automatic: GT_SIMD=sse2 or avx2 in the environment where set, else AVX2 where the CPU has it
void set_simd_path(SimdPath path) {
  if (path == SimdPath::automatic) {
    const char* env = std::getenv("GT_SIMD");
    const std::string_view e = env ? env : "";
    path = e == "sse2" ? SimdPath::sse2 : (e == "avx2" || cpu_has_avx2()) ? SimdPath::avx2 : SimdPath::sse2;
  }
  if (path == SimdPath::avx2 && !cpu_has_avx2()) path = SimdPath::sse2;
  g_simd_path.store(1 + static_cast<int>(path), std::memory_order_relaxed);
}

SimdPath simd_path() {
  if (g_simd_path.load(std::memory_order_relaxed) == 0) set_simd_path(SimdPath::automatic);
  return static_cast<SimdPath>(g_simd_path.load(std::memory_order_relaxed) - 1);
}

// ---- pass 1a: granule-granule slots [s0, s1), at most kPairBlock of them
template <class Law>
void System::pair_pass(const ForcePass& fp, size_t s0, size_t s1, ThreadSums& ts) {
  constexpr RollingModel RM = Law::kRolling;
  constexpr bool hysteretic = Law::kNormal == NormalLaw::hysteretic;
  const double dt = fp.dt;
  const int nm = mats_.size();
  const Vec3* __restrict X = p_.x.data();
  const Vec3* __restrict V = p_.v.data();
  const Vec3* __restrict W = p_.omega.data();
  const double* __restrict R = p_.radius.data();
  const double* __restrict M = p_.mass.data();
  const double* __restrict II = p_.inv_inertia.data();
  const int* __restrict MAT = p_.material.data();
  const PairParams* __restrict PC = pconst_.data();
  const int* __restrict pa = pa_.data();
  const int* __restrict pb = pb_.data();
  const uint8_t* __restrict pshift = pshift_.data();
  uint8_t* __restrict ptouch = ptouch_.data();
  Vec3* __restrict pshear = pshear_.data();
  Vec3* __restrict proll = proll_.data();
  Vec3* __restrict pF = pF_.data();
  Vec3* __restrict pTa = pTa_.data();
  Vec3* __restrict pTb = pTb_.data();
  double* __restrict pdmax = pdmax_.data();
  double* __restrict pun = pun_.data();
  double* __restrict puel = puel_.data();
  double* __restrict pdiss = pdiss_.data();
  // the periodic shifts, with the code of no shift exactly 0 (x - 0 = x: the same bits as no subtraction)
  Vec3 SH[27];
  for (int c = 0; c < 27; ++c) SH[c] = shifts_[c];
  SH[kNoShift] = {};
  const int n = static_cast<int>(s1 - s0);

  // 1. the separation test of every slot
  alignas(64) double bdx[kPairBlock], bdy[kPairBlock], bdz[kPairBlock], br2[kPairBlock];
  alignas(64) uint8_t bt[kPairBlock];
  for (int k = 0; k < n; ++k) {
    const size_t s = s0 + k;
    const int a = pa[s], b = pb[s];
    const Vec3 sh = SH[pshift[s]];
    const double dx = X[a].x - X[b].x - sh.x, dy = X[a].y - X[b].y - sh.y, dz = X[a].z - X[b].z - sh.z;
    const double r2 = dx * dx + dy * dy + dz * dz;
    const double rs = R[a] + R[b];
    bdx[k] = dx, bdy[k] = dy, bdz[k] = dz, br2[k] = r2;
    bt[k] = !(r2 >= rs * rs);
  }
  // 2. the touching slots (tl), and the slots that touch or just separated (act, in slot order; kSep marks
  // the separated ones)
  constexpr int kSep = 1 << 16;
  int tl[kPairBlock], act[kPairBlock];
  int nt = 0, na = 0;
  for (int k = 0; k < n; ++k) {  // without a branch (whether a slot touches is not predictable)
    const int t = bt[k], live = t | ptouch[s0 + k];
    tl[nt] = k, act[na] = t ? k : k | kSep;
    nt += t, na += live;
  }
  // 3. the touching contacts, kLanes at a time: gather, lanes, scatter
  PairLanes L;
  PairLedger G;
  int pidx[kLanes];
  const bool avx2 = fp.avx2;
  auto* const lanes_uniform = avx2 ? pair_lanes_avx2<Law, true> : pair_lanes_sse2<Law, true>;
  auto* const lanes_mixed = avx2 ? pair_lanes_avx2<Law, false> : pair_lanes_sse2<Law, false>;
  for (int base = 0; base < nt; base += kLanes) {
    const int m = std::min(kLanes, nt - base);
    // (two loops, each with few pointers: the particles' data, then the slots' state)
    for (int k = 0; k < m; ++k) {
      const size_t s = s0 + tl[base + k];
      const int a = pa[s], b = pb[s];
      L.ra[k] = R[a], L.rb[k] = R[b], L.ma[k] = M[a], L.mb[k] = M[b], L.ia[k] = II[a], L.ib[k] = II[b];
      const Vec3 vr = V[a] - V[b];
      L.vx[k] = vr.x, L.vy[k] = vr.y, L.vz[k] = vr.z;
      L.wax[k] = W[a].x, L.way[k] = W[a].y, L.waz[k] = W[a].z;
      L.wbx[k] = W[b].x, L.wby[k] = W[b].y, L.wbz[k] = W[b].z;
      pidx[k] = MAT[a] * nm + MAT[b];
    }
    for (int k = 0; k < m; ++k) {
      const int j = tl[base + k];
      const size_t s = s0 + j;
      L.dx[k] = bdx[j], L.dy[k] = bdy[j], L.dz[k] = bdz[j], L.r2[k] = br2[j];
      L.sx[k] = pshear[s].x, L.sy[k] = pshear[s].y, L.sz[k] = pshear[s].z;
      if constexpr (RM == RollingModel::epsd)
        L.mx[k] = proll[s].x, L.my[k] = proll[s].y, L.mz[k] = proll[s].z;
      if constexpr (hysteretic) L.dmax[k] = pdmax[s];
      L.fx[k] = pF[s].x, L.fy[k] = pF[s].y, L.fz[k] = pF[s].z;
      L.tax[k] = pTa[s].x, L.tay[k] = pTa[s].y, L.taz[k] = pTa[s].z;
      L.tbx[k] = pTb[s].x, L.tby[k] = pTb[s].y, L.tbz[k] = pTb[s].z;
      L.un[k] = pun[s], L.uel[k] = puel[s];
    }
    // one material pair in the chunk (the common case): its parameters are the kernel's constants
    bool uniform = true;
    for (int k = 1; k < m; ++k) uniform &= pidx[k] == pidx[0];
    if (!uniform) {
      for (int k = 0; k < m; ++k) {
        const PairParams& P = PC[pidx[k]];
        L.estar[k] = P.estar, L.gstar[k] = P.gstar, L.beta[k] = P.beta, L.ct[k] = P.ct;
        L.mu[k] = P.mu, L.mur[k] = P.mur, L.ky[k] = P.ky, L.inv_e2[k] = P.inv_e2;
      }
    }
    (uniform ? lanes_uniform : lanes_mixed)(L, G, base, m, PC[pidx[0]], fp.law, dt, fp.watch);
    for (int k = 0; k < m; ++k) {
      const size_t s = s0 + tl[base + k];
      pshear[s] = {L.sx[k], L.sy[k], L.sz[k]};
      if constexpr (RM == RollingModel::epsd) proll[s] = {L.mx[k], L.my[k], L.mz[k]};
      if constexpr (hysteretic) pdmax[s] = L.dmax[k];
      pF[s] = {L.fx[k], L.fy[k], L.fz[k]};
      pTa[s] = {L.tax[k], L.tay[k], L.taz[k]};
      pTb[s] = {L.tbx[k], L.tby[k], L.tbz[k]};
      pun[s] = L.un[k], puel[s] = L.uel[k], ptouch[s] = 1;
      if (!fp.setup) pdiss[s] += G.dtot[base + k];
    }
  }
  // 4. in slot order: the separated slots, the overlap watch, the ledger sums
  double acc_n = 0.0, acc_slip = 0.0, acc_roll = 0.0, acc_damp = 0.0, acc_el = 0.0;
  for (int i = 0, j = 0; i < na; ++i) {
    if (act[i] & kSep) {
      // separated: the last half of the work, then forget the history (keep the dissipation)
      const int k = act[i] & (kSep - 1);
      const size_t s = s0 + k;
      const int a = pa[s], b = pb[s];
      const Vec3 en = (1.0 / std::sqrt(br2[k])) * Vec3{bdx[k], bdy[k], bdz[k]};
      const Vec3 vr = V[a] - V[b], wrel = W[a] - W[b];
      const double Wt = 0.5 * dt * (dot(pF[s], vr) + dot(pTa[s], W[a]) + dot(pTb[s], W[b]));
      Vec3 roll_old{};
      if constexpr (RM == RollingModel::epsd) roll_old = proll[s];
      if constexpr (RM == RollingModel::cdt)
        roll_old = (1.0 / (R[a] + R[b])) * (R[b] * pTa[s] - R[a] * pTb[s]);
      const ContactDissipation D = separated(dt, Wt, pF[s], en, vr, roll_old, wrel, pun[s], puel[s]);
      if (!fp.setup) {
        acc_n += D.normal;
        acc_slip += D.tangential;
        acc_roll += D.rolling;
        pdiss[s] += D.total();
      }
      ptouch[s] = 0, pshear[s] = {}, pF[s] = {}, pTa[s] = {}, pTb[s] = {};
      if constexpr (RM == RollingModel::epsd) proll[s] = {};
      pun[s] = 0.0, puel[s] = 0.0;
      if constexpr (hysteretic) pdmax[s] = 0.0;
      continue;
    }
    // touching (the j-th of the list)
    const bool pinched = G.watch[j] != 0.0 && [&] {
      const size_t s = s0 + act[i];
      const int a = pa[s], b = pb[s];
      return ts.watch_overlap(fp, G.delta[j], std::min(R[a], R[b]), 0, static_cast<long long>(s), a, b);
    }();
    if (!fp.setup) {
      acc_n += G.dn[j];
      acc_damp += G.damp[j];
      acc_slip += G.dslip[j];
      acc_roll += G.droll[j];
      if (pinched) ts.A[fp.L.pinch(0)] += G.dtot[j];
    }
    acc_el += G.el[j];
    ++j;
  }
  double* A = ts.A;
  const AccLayout& AL = fp.L;
  A[AL.diss(0, Law::kNormalMechanism)] += acc_n;
  A[AL.diss(0, kTangentialSlip)] += acc_slip;
  A[AL.diss(0, kRolling)] += acc_roll;
  A[AL.diss(0, kDamping)] += acc_damp;
  A[AL.elastic()] += acc_el;
  A[AL.touching()] += static_cast<double>(nt);  // the sum of nt ones: exact
}

#define GT_PAIR_PASS(NL, TS, RM)                                                                         \
  template void System::pair_pass<ContactLaw<NormalLaw::NL, TangentialStiffness::TS, RollingModel::RM>>( \
      const ForcePass&, size_t, size_t, ThreadSums&);
GT_PAIR_PASS(hertz_mindlin, mindlin, none)
GT_PAIR_PASS(hertz_mindlin, mindlin, cdt)
GT_PAIR_PASS(hertz_mindlin, mindlin, epsd)
GT_PAIR_PASS(hysteretic, linear, none)
GT_PAIR_PASS(hysteretic, linear, cdt)
GT_PAIR_PASS(hysteretic, linear, epsd)
GT_PAIR_PASS(hysteretic, mindlin, none)
GT_PAIR_PASS(hysteretic, mindlin, cdt)
GT_PAIR_PASS(hysteretic, mindlin, epsd)
#undef GT_PAIR_PASS

}  // namespace gt::dem
