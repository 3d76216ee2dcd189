// SPDX-License-Identifier: MIT
// The pair pass's vector kernel (dem/src/system_pairs.cpp) has an SSE2 and an AVX2 build: both must give the
// same bits (the same IEEE operations in the same order, no FMA), for every contact law and rolling model,
// with one material pair per chunk of contacts and with several.
#include <gtest/gtest.h>
#include <omp.h>

#include <cstring>
#include <string>
#include <vector>

#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"

using namespace gt::dem;

namespace {

struct Law {
  NormalLaw normal;
  TangentialStiffness tangential;
};

// B1's bed (bench/b1), 40 steps; every third granule of a second granule material where `mixed`. Returns
// the trajectory and every ledger and pinch term, as doubles.
std::vector<double> run(const Dump& dump, Law law, RollingModel rolling, bool mixed) {
  SystemConfig c;
  c.box.lo = {0, 0, -0.01};
  c.box.hi = {0.084, 0.084, 0.08};
  c.box.periodic = {true, true, false};
  c.dt = 1.309304e-6;
  c.skin = 3e-4;
  c.model.normal = law.normal;
  c.model.tangential = law.tangential;
  c.model.rolling = rolling;
  MaterialTable m;
  m.add({"g", 1150, 6e8, 0.43, 5e7});
  m.add({"w", 7850, 6e8, 0.43, 5e7});
  m.add({"h", 1300, 9e8, 0.40, 7e7});
  m.set_pair(0, 0, {0.65, 0.5, 0.05});
  m.set_pair(0, 1, {0.65, 0.25, 0.01});
  m.set_pair(0, 2, {0.55, 0.4, 0.03});
  m.set_pair(1, 1, {0.65, 0.25, 0.01});
  m.set_pair(1, 2, {0.65, 0.25, 0.01});
  m.set_pair(2, 2, {0.75, 0.3, 0.02});
  System s(c, m);
  s.add_wall(Wall::plane({0, 0, 0}, {0, 0, 1}, 1, "bottom"));
  s.wall_mutable(0).velocity = {-1, 0, 0};
  s.add_wall(Wall::plane({0, 0, 0.0251486}, {0, 0, -1}, 1, "plate").with_servo(7056, 2.0));
  for (const auto& a : dump.atoms)
    s.add_particle(a.id, mixed && a.id % 3 == 0 ? 2 : 0, a.radius, a.x, a.v, a.omega);
  s.set_guards({.max_overlap_fraction = 1.0, .pinch_overlap_fraction = 0.004});
  s.run(40);
  std::vector<double> out;
  const Particles& p = s.particles();
  for (size_t i = 0; i < p.size(); ++i)
    for (int k = 0; k < 3; ++k) out.insert(out.end(), {p.x[i][k], p.v[i][k], p.omega[i][k]});
  const EnergyLedger& L = s.ledger();
  out.insert(out.end(), {L.kinetic, L.rotational, L.potential, L.elastic, L.initial_total});
  for (const auto& d : L.dissipated) out.insert(out.end(), d.begin(), d.end());
  out.insert(out.end(), L.wall_work.begin(), L.wall_work.end());
  for (const PinchClass& pc : s.pinches().classes)
    out.insert(out.end(), {static_cast<double>(pc.contact_steps), pc.max_fraction, pc.dissipated});
  out.push_back(static_cast<double>(s.touching_pairs()));
  return out;
}

}  // namespace

TEST(SimdPath, Sse2AndAvx2GiveTheSameBitsForEveryLaw) {
  set_simd_path(SimdPath::avx2);
  const bool avx2 = simd_path() == SimdPath::avx2;
  set_simd_path(SimdPath::automatic);
  if (!avx2) GTEST_SKIP() << "this CPU has no AVX2: only the SSE2 build runs";
  const int saved = omp_get_max_threads();
  omp_set_num_threads(1);
  const Dump dump = read_liggghts_dump(std::string(GT_SOURCE_DIR) + "/bench/b1/start_state.dump");
  const Law laws[] = {{NormalLaw::hertz_mindlin, TangentialStiffness::mindlin},
                      {NormalLaw::hysteretic, TangentialStiffness::linear},
                      {NormalLaw::hysteretic, TangentialStiffness::mindlin}};
  for (const Law& law : laws)
    for (RollingModel rolling : {RollingModel::none, RollingModel::cdt, RollingModel::epsd})
      for (bool mixed : {false, true}) {
        set_simd_path(SimdPath::sse2);
        const std::vector<double> a = run(dump, law, rolling, mixed);
        set_simd_path(SimdPath::avx2);
        const std::vector<double> b = run(dump, law, rolling, mixed);
        const std::string what = "normal law " + std::to_string(static_cast<int>(law.normal)) +
                                 ", tangential " + std::to_string(static_cast<int>(law.tangential)) +
                                 ", rolling " + std::to_string(static_cast<int>(rolling)) +
                                 (mixed ? ", two materials" : "");
        ASSERT_EQ(a.size(), b.size()) << what;
        EXPECT_GT(a.back(), 20000.0) << what;  // touching pairs: a dense bed
        EXPECT_EQ(std::memcmp(a.data(), b.data(), a.size() * sizeof(double)), 0) << what;
      }
  set_simd_path(SimdPath::automatic);
  omp_set_num_threads(saved);
}
