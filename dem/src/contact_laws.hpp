// SPDX-License-Identifier: MIT
// Contact force laws, one inlined function per (normal law, tangential rule, rolling model), chosen once per
// step by template dispatch (no virtual call per contact). All quantities SI. `eval` has no branch: every
// case (Coulomb slip or stick, loading or unloading, the CDT limit, the EPSD cap) is a select, so that the
// pair pass's lane loop vectorises (system_pairs.cpp); a select gives the bits the branch gave.
//
// Normal, Hertz-Mindlin (LIGGGHTS `gran model hertz`, normal_model_hertz.h; B1 README):
//   k_n = 4/3 E* sqrt(R* d),  S_n = 2 E* sqrt(R* d),  gamma_n = -2 sqrt(5/6) beta sqrt(S_n m*),
//   beta = ln e / sqrt(ln^2 e + pi^2),   F_n = k_n d - gamma_n v_n   (v_n < 0 approaching; F_n may be < 0)
//   stored energy U_n = 2/5 k_n d^2 (= 8/15 E* sqrt(R*) d^(5/2)).
// Normal, hysteretic spring (Walton & Braun 1986; EDEM "Hysteretic Spring";
// docs/physics/contact-laws.md#hysteretic-spring):
//   K1 = 5 R* min(Y1,Y2), K2 = K1/e^2, d0 = d_max (1 - K1/K2);
//   F_n = K1 d while d >= d_max (loading, d_max = d), else F_n = max(0, K2 (d - d0)); U_n = F_n^2/(2 K2).
//   d_max is forgotten when the spheres separate (d <= 0).
// Tangential spring with history (LIGGGHTS tangential_model_history.h; Mindlin & Deresiewicz 1953):
//   s += v_t,rel dt, projected on the tangent plane; F_t = -k_t s (- gamma_t v_t,rel while sticking, Hertz
//   only, gamma_t = -2 sqrt(5/6) beta sqrt(S_t m*), S_t = k_t); Coulomb |F_t| <= mu |F_n| by rescaling s. k_t
//   = 8 G* sqrt(R* d) (Mindlin; always for Hertz-Mindlin) or kappa K1 (linear, hysteretic law only). U_t =
//   1/2 k_t |s|^2.
// Rolling resistance (torque on partner a; b gets the opposite):
//   CDT (EDEM standard rolling friction; LIGGGHTS rolling_model_cdt.h): M = -mu_r F_el R* w_rel/|w_rel|
//     with the twisting part removed, F_el the elastic normal force (k_n d for Hertz), w_rel = w_a - w_b;
//     limited so that it cannot reverse w_rel within one step: |M| <= |w_rel,t| / ((1/I_a + 1/I_b) dt).
//     (LIGGGHTS uses R - d/2 instead of R* against walls; we use R* = R for walls.)
//   EPSD (Ai et al. 2011, Powder Technol. 206:269): M += -k_r w_rel dt (tangent part), |M| <= mu_r R* F_el,
//     k_r = 2.25 k_n mu_r^2 R*^2 (k_n = K1 for the hysteretic law); U_r = |M|^2/(2 k_r); no viscous part.
#pragma once

#include <cmath>

#include "granutherm/dem/material.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/dem/vec3.hpp"

namespace gt::dem {

// Component-wise c ? a : b (a select, not a branch: vectorises as a blend).
inline Vec3 select(bool c, const Vec3& a, const Vec3& b) {
  return {c ? a.x : b.x, c ? a.y : b.y, c ? a.z : b.z};
}

struct ContactIn {
  Vec3 en;                     // unit normal, partner b -> a
  double delta;                // overlap > 0
  Vec3 vr;                     // v_a - v_b (b: wall surface velocity at the contact point)
  double cri, crj;             // lever arms R - delta/2 (crj = 0 for walls)
  Vec3 wa, wb;                 // angular velocities (wb: wall's)
  double rstar, mstar, inv_i;  // R*, m*, 1/I_a + 1/I_b
};

struct ContactState {
  Vec3 shear, roll;
  double dmax;
};

struct ContactOut {
  double fn;
  Vec3 ft, mroll;
  double un, ut, ur, ur_old;
  double tangential_damping;  // gamma_t |v_t|^2 dt of this step [J]
};

template <NormalLaw NL, TangentialStiffness TS, RollingModel RM>
struct ContactLaw {
  static constexpr int kNormalMechanism = NL == NormalLaw::hertz_mindlin ? kDamping : kNormalHysteresis;
  static constexpr NormalLaw kNormal = NL;
  static constexpr RollingModel kRolling = RM;

  [[gnu::always_inline]] static inline ContactOut eval(const ContactIn& in, const PairParams& pair,
                                                       const StepParams& step, ContactState& st) {
    const double estar = pair.estar, gstar = pair.gstar, beta = pair.beta, ct = pair.ct, mu = pair.mu;
    const double mur = pair.mur, ky = pair.ky, inv_e2 = pair.inv_e2;
    const double kappa = step.kappa, hdt = step.hdt, dt = step.dt;
    constexpr double kSqrt56 = 0.91287092917527685576;
    ContactOut o;
    const Vec3 en = in.en;
    const double d = in.delta;
    const double vn = dot(in.vr, en);
    // relative tangential velocity of the contact points
    const Vec3 vtr = in.vr - vn * en + cross(en, in.cri * in.wa + in.crj * in.wb);
    double fel, kn, kt, gt = 0.0;
    if constexpr (NL == NormalLaw::hertz_mindlin) {
      const double sq = std::sqrt(in.rstar * d);
      kn = (4.0 / 3.0) * estar * sq;
      fel = kn * d;
      const double gn = -2.0 * kSqrt56 * beta * std::sqrt(2.0 * estar * sq * in.mstar);
      gt = gn * ct;
      o.fn = fel - gn * vn;
      kt = 8.0 * gstar * sq;
      o.un = 0.4 * kn * d * d;
    } else {
      const double k1 = ky * in.rstar, k2 = k1 * inv_e2;
      // loading (d >= d_max) or unloading, as selects (std::max(0, x) is 0 < x ? x : 0)
      const bool loading = d >= st.dmax;
      const double unloaded = k2 * (d - st.dmax * (1.0 - k1 / k2));
      fel = loading ? k1 * d : (0.0 < unloaded ? unloaded : 0.0);
      st.dmax = loading ? d : st.dmax;
      kn = k1;
      o.fn = fel;
      o.un = fel * fel / (2.0 * k2);
      if constexpr (TS == TangentialStiffness::linear) {
        kt = kappa * k1;
      } else {
        kt = 8.0 * gstar * std::sqrt(in.rstar * d);
      }
    }
    // tangential spring with history and Coulomb limit (slip or stick as selects; the slip ratio's value is
    // used only where it slips, so a 0/0 where it sticks does not matter)
    Vec3 s = st.shear + hdt * vtr;
    s -= dot(s, en) * en;
    const Vec3 ft0 = -kt * s;
    const double cap = mu * std::abs(o.fn);
    const double s2 = dot(s, s);
    const bool slip = kt * kt * s2 > cap * cap;
    const double ratio = cap / (kt * std::sqrt(s2));
    Vec3 ft = select(slip, ft0 * ratio, ft0);
    s = select(slip, s * ratio, s);
    o.tangential_damping = 0.0;
    if constexpr (NL == NormalLaw::hertz_mindlin) {
      ft = select(slip, ft, ft0 - gt * vtr);
      o.tangential_damping = slip ? 0.0 : gt * dot(vtr, vtr) * dt;
    }
    st.shear = s;
    o.ft = ft;
    o.ut = 0.5 * kt * dot(s, s);
    // rolling resistance (the cases without a moment as selects of 0)
    o.ur = 0.0;
    o.ur_old = 0.0;
    o.mroll = {};
    if constexpr (RM == RollingModel::cdt) {
      const Vec3 wrel = in.wa - in.wb;
      const double wm2 = dot(wrel, wrel);
      const Vec3 wt = wrel - dot(wrel, en) * en;
      const double scale0 = mur * fel * in.rstar / std::sqrt(wm2);
      const double lim = 1.0 / (in.inv_i * dt);  // |M| <= |w_t| / ((1/Ia+1/Ib) dt)
      const double scale = scale0 > lim ? lim : scale0;
      o.mroll = select(wm2 > 0.0, -scale * wt, Vec3{});
    } else if constexpr (RM == RollingModel::epsd) {
      const double kr = 2.25 * kn * mur * mur * in.rstar * in.rstar;
      const bool on = kr > 0.0;
      o.ur_old = on ? 0.5 * dot(st.roll, st.roll) / kr : 0.0;
      const Vec3 wrel = in.wa - in.wb;
      Vec3 m = st.roll - (kr * hdt) * wrel;
      m -= dot(m, en) * en;
      const double mmax = mur * in.rstar * fel;
      const double m2 = dot(m, m);
      m = select(m2 > mmax * mmax, m * (mmax / std::sqrt(m2)), m);
      o.mroll = select(on, m, Vec3{});
      o.ur = on ? 0.5 * dot(m, m) / kr : 0.0;
    }
    return o;
  }
};

}  // namespace gt::dem
