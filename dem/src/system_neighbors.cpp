// SPDX-License-Identifier: MIT
// System's neighbor lists (system.hpp): linked cells with a Verlet skin, periodic images as shift codes,
// the particles sorted along the cells at each rebuild, pair and wall slots carried over with their
// contact history, the analytic walls' candidate slots, and the CSR index of the gather.
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <vector>

#include "granutherm/dem/system.hpp"
#include "system_internal.hpp"

namespace gt::dem {

using namespace detail;

// ---------------------------------------------------------------------------------------------------------
// Neighbor lists
// ---------------------------------------------------------------------------------------------------------
void System::rebuild() {
  ++rebuilds_;
  reset_wall_budgets();  // the slots and the particles' order change: query every sphere in full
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
    apply(p_.force), apply(p_.torque), apply(p_.body), apply(p_.external_force);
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
    apply(p_.force), apply(p_.torque), apply(p_.body), apply(p_.external_force), apply(cell_of);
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
#pragma omp parallel for schedule(static) if (n > kParallelMin) num_threads(step_threads_)
  for (int i = 0; i < n; ++i) {
    int c = 0;
    visit(i, [&](int, uint8_t) { ++c; });
    count[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) count[i + 1] += count[i];
  const size_t ns = static_cast<size_t>(count[n]);
  std::vector<int> na(ns), nb(ns);
  std::vector<uint8_t> nshift(ns);
#pragma omp parallel for schedule(static) if (n > kParallelMin) num_threads(step_threads_)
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
#pragma omp parallel for schedule(static) if (n > kParallelMin) num_threads(step_threads_)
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
    if (W.shape == Wall::Shape::analytic) return std::numeric_limits<double>::infinity();
    const Vec3 rad = rel - dot(rel, W.normal) * W.normal;
    const double rho = norm(rad);
    return W.shape == Wall::Shape::cylinder_inside ? W.radius - rho : rho - W.radius;
  };
  // analytic walls: one slot per candidate (surface, occurrence), after the plane/cylinder slots
  const double phase = analytic_phase();
  std::vector<int> wcount(n + 1, 0);
#pragma omp parallel for schedule(static) if (n > kParallelMin) num_threads(step_threads_)
  for (int i = 0; i < n; ++i) {
    int c = 0;
    for (int w = 0; w < nw; ++w) c += wall_distance(w, p_.x[i]) < p_.radius[i] + skin;
    if (analytic_) {
      SlotCandidates sc;
      analytic_->candidates(p_.x[i], p_.radius[i], phase, skin, sc);
      c += sc.size;
    }
    wcount[i + 1] = c;
  }
  for (int i = 0; i < n; ++i) wcount[i + 1] += wcount[i];
  const size_t nws = static_cast<size_t>(wcount[n]);
  std::vector<int> nwp(nws), nww(nws);
  std::vector<uint8_t> nwsurf(nws, kNoSurface), nwocc(nws, 0);
#pragma omp parallel for schedule(static) if (n > kParallelMin) num_threads(step_threads_)
  for (int i = 0; i < n; ++i) {
    int k = wcount[i];
    for (int w = 0; w < nw; ++w)
      if (wall_distance(w, p_.x[i]) < p_.radius[i] + skin) nwp[k] = i, nww[k] = w, ++k;
    if (analytic_) {
      SlotCandidates sc;
      analytic_->candidates(p_.x[i], p_.radius[i], phase, skin, sc);
      for (int c = 0; c < sc.size; ++c, ++k) {
        nwp[k] = i, nww[k] = analytic_wall_of_surface_[sc.surface[c]];
        nwsurf[k] = sc.surface[c], nwocc[k] = sc.occurrence[c];
      }
    }
  }
  analytic_phase_at_rebuild_ = phase;
  {
    auto live = [&](size_t s) { return wtouch_[s] != 0 || wdiss_[s] != 0.0; };
    build_index(nwold, live, okw);
    std::vector<uint8_t> matched(nwold, 0), t(nws, 0);
    std::vector<Vec3> sh(nws), ro(nws), F(nws), T(nws), tq(nws);
    std::vector<double> dm(nws, 0.0), un(nws, 0.0), uel(nws, 0.0), di(nws, 0.0), dl(nws, 0.0);
#pragma omp parallel for schedule(static) if (n > kParallelMin) num_threads(step_threads_)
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

}  // namespace gt::dem
