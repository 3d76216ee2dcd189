// SPDX-License-Identifier: MIT
#include "granutherm/coupling/contact_conduction.hpp"

#include <omp.h>

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <stdexcept>
#include <string>

#include "granutherm/thermal/contact_conductance.hpp"

namespace gt::coupling {

namespace {
constexpr int kBlock = 256;  // spheres per block of pass 2 (fixed: the wall-heat sum's bits)
constexpr double kQuarterPi = 0.25 * std::numbers::pi;

// 4 k1 k2/(k1 + k2), 0 if either conductivity vanishes (LIGGGHTS: hc = 0 for k < SMALL)
double conductance_factor(double k1, double k2) {
  return (k1 > 1e-300 && k2 > 1e-300) ? thermal::conductivity_factor(k1, k2) : 0.0;
}
}  // namespace

ContactConduction::ContactConduction(const dem::System& sys, ContactConductionOptions options)
    : o_(std::move(options)) {
  const dem::MaterialTable& mats = sys.materials();
  nm_ = mats.size();
  auto need = [&](const std::vector<double>& v, const char* what) {
    if (static_cast<int>(v.size()) < nm_)
      throw std::invalid_argument(std::string("contact conduction: ") + what +
                                  " needs one value per DEM material (" + std::to_string(nm_) + ")");
  };
  need(o_.conductivity, "conductivity");
  need(o_.heat_capacity, "heat_capacity");
  for (int m = 0; m < nm_; ++m)
    if (!(o_.conductivity[m] >= 0.0) || !std::isfinite(o_.conductivity[m]))
      throw std::invalid_argument("contact conduction: conductivity of material " + mats[m].name +
                                  " must be finite and >= 0");
  if (!(o_.initial_temperature_K > 0.0))
    throw std::invalid_argument("contact conduction: initial temperature must be > 0 K");
  correct_ = !o_.youngs_modulus_original.empty();
  if (correct_) need(o_.youngs_modulus_original, "youngs_modulus_original");
  kfac_.assign(static_cast<size_t>(nm_ * nm_), 0.0);
  dscale_.assign(static_cast<size_t>(nm_ * nm_), 1.0);
  for (int i = 0; i < nm_; ++i)
    for (int j = 0; j < nm_; ++j) {
      kfac_[i * nm_ + j] = conductance_factor(o_.conductivity[i], o_.conductivity[j]);
      if (correct_) {
        // LIGGGHTS FixHeatGranCond::init: ratio = (Y*_ij / Y*_orig,ij)^(1/stressStrainExponent), Hertz 3/2
        auto estar = [&](double Ei, double Ej) {
          const double ni = mats[i].poisson_ratio, nj = mats[j].poisson_ratio;
          return 1.0 / ((1.0 - ni * ni) / Ei + (1.0 - nj * nj) / Ej);
        };
        const double Eo_i = o_.youngs_modulus_original[i], Eo_j = o_.youngs_modulus_original[j];
        if (!(Eo_i > 0.0) || !(Eo_j > 0.0))
          throw std::invalid_argument("contact conduction: youngs_modulus_original must be > 0");
        const double r = estar(mats[i].youngs_modulus(), mats[j].youngs_modulus()) / estar(Eo_i, Eo_j);
        dscale_[i * nm_ + j] = std::pow(r, 2.0 / 3.0);
      }
    }
  wall_T_.assign(static_cast<size_t>(sys.num_walls()), 0.0);
  wall_mat_.assign(static_cast<size_t>(sys.num_walls()), 0);
  for (int w = 0; w < sys.num_walls(); ++w) {
    wall_T_[w] = w < static_cast<int>(o_.wall_temperature_K.size()) ? o_.wall_temperature_K[w] : 0.0;
    wall_mat_[w] = sys.wall(w).material;
  }
  const auto& p = sys.particles();
  for (size_t i = 0; i < p.size(); ++i)
    if (p.body[i] >= 0)
      throw std::invalid_argument("contact conduction: free spheres only (the system has rigid bodies)");
  T_.assign(p.size(), o_.initial_temperature_K);
  ids_ = p.id;
  dt_C_.resize(p.size());
  C_.resize(p.size());
  for (size_t i = 0; i < p.size(); ++i) {
    const double cp = o_.heat_capacity[p.material[i]];
    if (!(cp > 0.0))
      throw std::invalid_argument("contact conduction: heat capacity of a granule material must be > 0");
    C_[i] = p.mass[i] * cp;
    dt_C_[i] = sys.dt() / C_[i];
  }
  rebuilds_seen_ = sys.rebuild_count();
}

void ContactConduction::sync(const dem::System& sys) {
  const auto& p = sys.particles();
  if (sys.rebuild_count() == rebuilds_seen_ && p.size() == ids_.size()) return;
  rebuilds_seen_ = sys.rebuild_count();
  // (id, T) of the old order, sorted by id; the new order looks its ids up (a sphere added since
  // starts at the initial temperature, a removed one is dropped)
  by_id_.resize(ids_.size());
  for (size_t i = 0; i < ids_.size(); ++i) by_id_[i] = {ids_[i], T_[i]};
  std::sort(by_id_.begin(), by_id_.end());
  const size_t n = p.size();
  T_.resize(n), dt_C_.resize(n), C_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (p.body[i] >= 0)
      throw std::invalid_argument("contact conduction: free spheres only (the system has rigid bodies)");
    const long long id = p.id[i];
    const auto it = std::lower_bound(by_id_.begin(), by_id_.end(), std::pair<long long, double>{id, -1e300});
    T_[i] = (it != by_id_.end() && it->first == id) ? it->second : o_.initial_temperature_K;
    C_[i] = p.mass[i] * o_.heat_capacity[p.material[i]];
    dt_C_[i] = sys.dt() / C_[i];
  }
  ids_ = p.id;  // same size after the first sync: no allocation
}

void ContactConduction::step(const dem::System& sys) {
  sync(sys);
  if (correct_)
    step_t<true>(sys);
  else
    step_t<false>(sys);
  ++steps_;
}

template <bool kAreaCorrection>
void ContactConduction::step_t(const dem::System& sys) {
  const dem::ContactSlots v = sys.contact_slots();
  const auto& p = sys.particles();
  const int n = static_cast<int>(p.size());
  const size_t ns = v.pairs;
  if (q_.size() < ns) q_.resize(ns);  // grows at a rebuild now and then, never per step
  // pass 2 in blocks of fixed size, each with its own wall-heat sum: the same bits at any thread count
  const int nblocks = (n + kBlock - 1) / kBlock;
  if (acc_.size() < static_cast<size_t>(nblocks)) acc_.assign(static_cast<size_t>(nblocks), 0.0);
  const int nm = nm_;
  const double* __restrict K = kfac_.data();
  const double* __restrict DS = dscale_.data();
  const int* __restrict MAT = p.material.data();
  const double* __restrict R = v.radius;
  const int* __restrict PA = v.pair_a;
  const int* __restrict PB = v.pair_b;
  const dem::Vec3* __restrict X = v.x;
  const dem::Vec3* __restrict SH = v.shifts;
  const uint8_t* __restrict SHIFT = v.pair_shift;
  const int* __restrict CS = v.pair_start;
  const int* __restrict CE = v.pair_entry;
  const int* __restrict WS = v.wall_start;
  const int* __restrict WI = v.wall_index;
  const uint8_t* __restrict WT = v.wall_touching;
  const double* __restrict WD = v.wall_overlap;
  const double* __restrict TW = wall_T_.data();
  const int* __restrict WM = wall_mat_.data();
  const int nwalls = static_cast<int>(wall_T_.size());
  const double* __restrict DTC = dt_C_.data();
  double* __restrict T = T_.data();
  double* __restrict Q = q_.data();
  double* __restrict ACC = acc_.data();
  const double dt = sys.dt();

#pragma omp parallel if (n > o_.parallel_min) num_threads(std::max(1, sys.step_threads()))
  {
    const int t = omp_get_thread_num(), nth = omp_get_num_threads();
    // pass 1: pair slots, flux into pair_a from the temperatures before this step. LIGGGHTS' lens area
    // -pi/4 (r - S)(r + S)(r + D)(r - D)/r^2 (S = R_a + R_b, D = R_a - R_b) written in r^2:
    // pi/4 (S^2 - r^2)(r^2 - D^2)/r^2, clamped to 0 for pairs apart (r >= S, exactly where the DEM's
    // touching flag is 0: the same positions and arithmetic), so the loop needs no branch (and to 0 for
    // r <= |D|, one sphere inside the other, which the DEM's overlap limit never lets happen).
    const size_t s0 = ns * t / nth, s1 = ns * (t + 1) / nth;
    for (size_t s = s0; s < s1; ++s) {
      const int a = PA[s], b = PB[s];
      const dem::Vec3 d = X[a] - X[b] - SH[SHIFT[s]];
      double r2 = dem::dot(d, d);
      const double Ra = R[a], Rb = R[b], S = Ra + Rb, D = Ra - Rb;
      const int mp = MAT[a] * nm + MAT[b];
      if constexpr (kAreaCorrection) {
        const double r = S - (S - std::sqrt(r2)) * DS[mp];
        r2 = r * r;
      }
      const double g = std::max(0.0, S * S - r2) * std::max(0.0, r2 - D * D);
      // sqrt(g/r^2) as sqrt(g r^2) (1/r^2): the root and the division do not wait for each other
      const double inv_r2 = 1.0 / r2;
      Q[s] = K[mp] * (std::sqrt(kQuarterPi * g * r2) * inv_r2) * (T[b] - T[a]);
    }
#pragma omp barrier
    // pass 2: per sphere, its pair fluxes in CSR order plus the wall fluxes, then the Euler update
#pragma omp for schedule(static)
    for (int blk = 0; blk < nblocks; ++blk) {
      double heat_in = 0.0;
      const int p0 = blk * kBlock, p1 = std::min(n, p0 + kBlock);
      for (int i = p0; i < p1; ++i) {
        double sum = 0.0;
        for (int e = CS[i]; e < CS[i + 1]; ++e) {
          const int code = CE[e];  // 2 slot + side; side 1 (pair_b) takes -Q: flip the sign bit, no branch
          const uint64_t flip = static_cast<uint64_t>(code & 1) << 63;
          sum += std::bit_cast<double>(std::bit_cast<uint64_t>(Q[code >> 1]) ^ flip);
        }
        const double Ti = T[i];
        for (int e = WS[i]; e < WS[i + 1]; ++e) {
          const int w = WI[e];
          if (!WT[e] || w >= nwalls || !(TW[w] > 0.0)) continue;
          const int mp = MAT[i] * nm + WM[w];
          double delta = WD[e];
          if constexpr (kAreaCorrection) delta *= DS[mp];
          const double qw = K[mp] * std::sqrt(thermal::lens_area_wall(R[i], delta)) * (TW[w] - Ti);
          sum += qw;
          heat_in += qw;
        }
        T[i] = Ti + sum * DTC[i];
      }
      ACC[blk] = heat_in * dt;
    }
  }
  // the blocks in order: the same bits at any thread count
  double h = 0.0;
  for (int blk = 0; blk < nblocks; ++blk) h += ACC[blk];
  wall_heat_ += h;
}

double ContactConduction::thermal_energy_J() const {
  double e = 0.0;
  for (size_t i = 0; i < T_.size(); ++i) e += C_[i] * T_[i];
  return e;
}

double ContactConduction::mean_temperature_K() const {
  double e = 0.0, c = 0.0;
  for (size_t i = 0; i < T_.size(); ++i) e += C_[i] * T_[i], c += C_[i];
  return c > 0.0 ? e / c : o_.initial_temperature_K;
}

}  // namespace gt::coupling
