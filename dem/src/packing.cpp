// SPDX-License-Identifier: MIT
#include "granutherm/dem/packing.hpp"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <locale>
#include <map>
#include <numbers>
#include <sstream>
#include <stdexcept>

// common/error.hpp's SimulationError(std::string) trips GCC 12 -Wmissing-field-initializers (designated
// init).
#include "granutherm/common/error.hpp"

#include "granutherm/common/checkpoint_io.hpp"

namespace gt::dem {

double NormalSampler::uniform() {
  return static_cast<double>(rng_() >> 11) * 0x1.0p-53;
}

double NormalSampler::normal() {
  if (have_spare_) {
    have_spare_ = false;
    return spare_;
  }
  double u1;
  do u1 = uniform();
  while (u1 <= 0.0);
  const double u2 = uniform();
  const double r = std::sqrt(-2.0 * std::log(u1));
  spare_ = r * std::sin(2.0 * std::numbers::pi * u2);
  have_spare_ = true;
  return r * std::cos(2.0 * std::numbers::pi * u2);
}

namespace {
constexpr char kSamplerMagic[9] = "GTDEMRNG";
constexpr uint32_t kSamplerVersion = 1;
}  // namespace

void NormalSampler::save_checkpoint(std::ostream& out) const {
  std::ostringstream state;
  state.imbue(std::locale::classic());
  state << rng_;
  ckpt::Writer w(out, kSamplerMagic, kSamplerVersion);
  w.str(state.str());
  w.boolean(have_spare_);
  w.pod(spare_);
  w.finish("NormalSampler");
}

void NormalSampler::restore_checkpoint(std::istream& in) {
  ckpt::Reader r(in, kSamplerMagic, kSamplerVersion, "NormalSampler checkpoint");
  const std::string text = r.str("mt19937_64 state");
  const bool have_spare = r.boolean("have_spare");
  const auto spare = r.pod<double>("spare");
  r.finish();
  std::istringstream state(text);
  state.imbue(std::locale::classic());
  std::mt19937_64 rng;
  state >> rng;
  if (state.fail() || !(state >> std::ws).eof()) r.fail("corrupted data: mt19937_64 state");
  rng_ = rng;
  have_spare_ = have_spare;
  spare_ = spare;
}

std::vector<double> truncated_normal_diameters(size_t n, double mean, double sigma, uint64_t seed,
                                               double truncation) {
  if (!(mean > 0) || !(sigma >= 0) || !(truncation >= 0))
    throw std::invalid_argument("truncated_normal_diameters: need mean > 0, sigma >= 0, truncation >= 0");
  NormalSampler s(seed);
  std::vector<double> d;
  d.reserve(n);
  const double lo = mean * (1 - truncation), hi = mean * (1 + truncation);
  while (d.size() < n) {
    const double x = mean + sigma * s.normal();
    if (x >= lo && x <= hi) d.push_back(x);
  }
  return d;
}

SpherePlacement loose_packing(const std::vector<double>& diameters, Vec3 lo, Vec3 hi, uint64_t seed,
                              double gap) {
  if (diameters.empty()) return {};
  const double dmax = *std::max_element(diameters.begin(), diameters.end());
  const double pitch = (1.0 + gap) * dmax;
  long long n[3];
  for (int k = 0; k < 3; ++k) n[k] = static_cast<long long>(std::floor((hi[k] - lo[k]) / pitch));
  const long long sites = n[0] * n[1] * n[2];
  if (n[0] < 1 || n[1] < 1 || n[2] < 1 || sites < static_cast<long long>(diameters.size()))
    throw std::invalid_argument("loose_packing: box holds " + std::to_string(std::max(0LL, sites)) +
                                " lattice sites, need " + std::to_string(diameters.size()));
  NormalSampler rng(seed);
  // fill the lowest z layers first (a bed under gravity), random order within the used sites
  std::vector<long long> order(static_cast<size_t>(std::min<long long>(sites, diameters.size())));
  for (size_t k = 0; k < order.size(); ++k) order[k] = static_cast<long long>(k);
  for (size_t k = order.size(); k > 1; --k) {
    const size_t j = static_cast<size_t>(rng.uniform() * static_cast<double>(k));
    std::swap(order[k - 1], order[std::min(j, k - 1)]);
  }
  SpherePlacement out;
  out.x.resize(diameters.size());
  out.radius.resize(diameters.size());
  for (size_t i = 0; i < diameters.size(); ++i) {
    const long long site = order[i];
    const long long ix = site % n[0], iy = (site / n[0]) % n[1], iz = site / (n[0] * n[1]);
    const double r = 0.5 * diameters[i];
    const double free = 0.5 * (pitch - diameters[i]);
    Vec3 c{lo.x + (ix + 0.5) * pitch, lo.y + (iy + 0.5) * pitch, lo.z + (iz + 0.5) * pitch};
    for (int k = 0; k < 3; ++k) c[k] += free * (2.0 * rng.uniform() - 1.0);
    out.x[i] = c;
    out.radius[i] = r;
  }
  return out;
}

Dump read_liggghts_dump(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ConfigError(path, 0, 0, "", "", "cannot open the dump file");
  Dump d;
  std::string line;
  int lineno = 0;
  long long natoms = -1;
  std::map<std::string, int> col;
  auto next = [&]() {
    if (!std::getline(in, line)) throw ConfigError(path, lineno, 0, "", "", "unexpected end of file");
    ++lineno;
  };
  while (std::getline(in, line)) {
    ++lineno;
    if (line.rfind("ITEM: TIMESTEP", 0) == 0) {
      next();
      d.timestep = std::stoll(line);
    } else if (line.rfind("ITEM: NUMBER OF ATOMS", 0) == 0) {
      next();
      natoms = std::stoll(line);
    } else if (line.rfind("ITEM: BOX BOUNDS", 0) == 0) {
      for (int k = 0; k < 3; ++k) {
        next();
        std::istringstream ss(line);
        ss >> d.lo[k] >> d.hi[k];
      }
    } else if (line.rfind("ITEM: ATOMS", 0) == 0) {
      std::istringstream ss(line.substr(11));
      std::string name;
      int k = 0;
      while (ss >> name) col[name] = k++;
      for (const char* need :
           {"id", "type", "radius", "mass", "x", "y", "z", "vx", "vy", "vz", "omegax", "omegay", "omegaz"})
        if (!col.count(need))
          throw ConfigError(path, lineno, 0, "ITEM: ATOMS", need,
                            "the dump needs columns id type radius mass "
                            "x y z vx vy vz omegax omegay omegaz");
      if (natoms < 0) throw ConfigError(path, lineno, 0, "NUMBER OF ATOMS", "", "missing before ITEM: ATOMS");
      std::vector<double> v(static_cast<size_t>(k));
      for (long long a = 0; a < natoms; ++a) {
        next();
        std::istringstream as(line);
        for (int c = 0; c < k; ++c)
          if (!(as >> v[c]))
            throw ConfigError(path, lineno, 0, "", line, "expected " + std::to_string(k) + " numbers");
        DumpAtom at;
        at.id = static_cast<long long>(v[col["id"]]);
        at.type = static_cast<int>(v[col["type"]]);
        at.radius = v[col["radius"]];
        at.mass = v[col["mass"]];
        at.x = {v[col["x"]], v[col["y"]], v[col["z"]]};
        at.v = {v[col["vx"]], v[col["vy"]], v[col["vz"]]};
        at.omega = {v[col["omegax"]], v[col["omegay"]], v[col["omegaz"]]};
        d.atoms.push_back(at);
      }
    }
  }
  if (d.atoms.empty()) throw ConfigError(path, lineno, 0, "", "", "no atoms found");
  return d;
}

}  // namespace gt::dem
