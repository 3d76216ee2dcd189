// SPDX-License-Identifier: MIT
// How granules enter the feed-section run: the initial channel fill and the hopper's flood feed
// (feed/insertion.hpp).
#include "granutherm/feed/insertion.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "granutherm/coupling/feed_heat.hpp"

namespace gt::feed {

using namespace gt::coupling;  // the DEM <-> heat layer below: FeedHeat, dem_from_case, granule frames

constexpr double kPi = std::numbers::pi;

double GranuleSource::next_diameter() {
  for (;;) {
    const double x = d_mean + sd * sizes.normal();
    if (x >= d_min && x <= d_max) return x;
  }
}

double GranuleSource::extent_max() const {
  return pellet ? 2.0 * pellet->bounding_radius() * d_max / pellet->reference_diameter : d_max;
}

int GranuleSource::spheres_per_granule() const {
  return pellet ? static_cast<int>(pellet->radius.size()) : 1;
}

namespace {

// Cells of the channel's bounding box for random sequential addition: is a sphere of radius r at x clear
// (by `gap`) of every sphere placed so far?
class FillGrid {
 public:
  FillGrid(double bore_radius, double z_out, double cell) : Rb_(bore_radius), cell_(cell) {
    ncz_ = static_cast<int>(std::ceil(z_out / cell)) + 1;
    ncx_ = static_cast<int>(std::ceil(2 * bore_radius / cell)) + 1;
    grid_.resize(static_cast<size_t>(ncz_ * ncx_ * ncx_));
  }
  bool is_free(const dem::Vec3& x, double r, double gap) const {
    int ci, cj, ck;
    cell_of(x, ci, cj, ck);
    for (int dk = -1; dk <= 1; ++dk)
      for (int dj = -1; dj <= 1; ++dj)
        for (int di = -1; di <= 1; ++di) {
          const int ii = ci + di, jj = cj + dj, kk = ck + dk;
          if (ii < 0 || jj < 0 || kk < 0 || ii >= ncx_ || jj >= ncx_ || kk >= ncz_) continue;
          for (int q : grid_[index(ii, jj, kk)]) {
            const dem::Vec3 d = x - pos_[q];
            const double rs = r + rad_[q] + gap;
            if (dot(d, d) < rs * rs) return false;
          }
        }
    return true;
  }
  void add(const dem::Vec3& x, double r) {
    int ci, cj, ck;
    cell_of(x, ci, cj, ck);
    grid_[index(ci, cj, ck)].push_back(static_cast<int>(pos_.size()));
    pos_.push_back(x), rad_.push_back(r);
  }

 private:
  void cell_of(const dem::Vec3& x, int& i, int& j, int& k) const {
    i = std::clamp(static_cast<int>((x.x + Rb_) / cell_), 0, ncx_ - 1);
    j = std::clamp(static_cast<int>((x.y + Rb_) / cell_), 0, ncx_ - 1);
    k = std::clamp(static_cast<int>(x.z / cell_), 0, ncz_ - 1);
  }
  size_t index(int i, int j, int k) const { return static_cast<size_t>((k * ncx_ + j) * ncx_ + i); }
  double Rb_, cell_;
  int ncz_ = 0, ncx_ = 0;
  std::vector<std::vector<int>> grid_;
  std::vector<dem::Vec3> pos_;
  std::vector<double> rad_;
};

// A pellet of diameter d: its body shape and its bounding radius.
struct Pellet {
  dem::BodyShape shape;
  double bound = 0.0, volume = 0.0;
};
Pellet next_pellet(GranuleSource& src) {
  const dem::ClumpTemplate& t = *src.pellet;
  const double scale = src.next_diameter() / t.reference_diameter;
  return {.shape = t.body(src.density, scale),
          .bound = t.bounding_radius() * scale,
          .volume = t.volume * scale * scale * scale};
}

// Uniform over SO(3): a normalised 4-D Gaussian (as dem::random_orientations).
dem::Quat random_orientation(dem::NormalSampler& s) {
  const double w = s.normal(), x = s.normal(), y = s.normal(), z = s.normal();
  return dem::normalized(dem::Quat{w, x, y, z});
}

// The two kinds of granule, as the strategies of fill_channel and flood_feed: the next granule of the source
// (its diameter drawn from `sizes`), its bounding radius, the volume that sets the fill's number of tries,
// its orientation (drawn from `places`; a sphere draws none), whether it is clear of the root, the bore and
// every wall at x (rho: the distance of x from the axis), its volume, and its addition as granule
// st.next_id (with its node, and its insertion time: from the feed, or prefilled).
// Whether a sphere (centre x, radius r) is clear of every wall of `geo` by at least `skin`: no surface within
// reach, and its centre not inside the flight (the query does not report a sphere wholly inside it, which a
// granule thinner than the flight can be).
bool clear_of_surfaces(const ScrewBarrelGeometry& geo, const dem::Vec3& x, double r, double skin,
                       WallContacts& wc) {
  wc.clear();
  geo.query({x.x, x.y, x.z}, r, 0.0, wc, skin);
  return wc.size == 0 && !geo.inside_flight({x.x, x.y, x.z}, 0.0);
}

struct Spheres {
  struct Granule {
    double r = 0.0;
  };
  GranuleSource& src;
  Granule next() { return {.r = 0.5 * src.next_diameter()}; }
  static double bound(const Granule& g) { return g.r; }
  double reference_volume() const { return kPi / 6.0 * src.d_mean * src.d_mean * src.d_mean; }
  dem::Quat orientation() { return {}; }
  bool clear_of_walls(const ScrewBarrelGeometry& geo, const FillChannel& ch, const Granule& g,
                      const dem::Vec3& x, double rho, const dem::Quat&, WallContacts& wc) const {
    const double r = g.r, d_max = src.d_max;
    if (rho + r > ch.bore_radius - 0.01 * d_max || rho - r < ch.root_radius + 0.01 * d_max) return false;
    return clear_of_surfaces(geo, x, r, 0.02 * d_max, wc);  // else too close to the flight or the end plate
  }
  static double volume(const Granule& g) { return 4.0 / 3.0 * kPi * g.r * g.r * g.r; }
  void add(dem::System& sys, const Granule& g, const dem::Vec3& x, const dem::Quat&, FeedState& st,
           FeedHeat* heat, bool from_feed) {
    const int i = sys.add_particle(st.next_id++, src.material, g.r, x);
    if (heat) heat->add_granule(st.next_id - 1, sys.particles().mass[i], from_feed);
    st.entered.push_back(from_feed ? sys.time() : -1.0);
  }
};

// Pellets: placed by their bounding spheres, at random orientations, every sphere of a pellet clear of the
// root, the bore and every wall; a pellet takes one id per sphere.
struct Pellets {
  using Granule = Pellet;
  GranuleSource& src;
  Granule next() { return next_pellet(src); }
  static double bound(const Granule& g) { return g.bound; }
  double reference_volume() const { return src.pellet->volume; }
  dem::Quat orientation() { return random_orientation(src.places); }
  bool clear_of_walls(const ScrewBarrelGeometry& geo, const FillChannel& ch, const Granule& pl,
                      const dem::Vec3& x, double /*rho*/, const dem::Quat& q, WallContacts& wc) const {
    const double Rb = ch.bore_radius, Rs = ch.root_radius, d_max = src.d_max;
    // every sphere clear of root and bore, and of the flight and the end plate (a geometry query each)
    for (size_t k = 0; k < pl.shape.offset.size(); ++k) {
      const dem::Vec3 xs = x + dem::rotate(q, pl.shape.offset[k]);
      const double rs = pl.shape.radius[k], rho_s = std::hypot(xs.x, xs.y);
      if (rho_s + rs > Rb - 0.01 * d_max || rho_s - rs < Rs + 0.01 * d_max) return false;
      if (!clear_of_surfaces(geo, xs, rs, 0.02 * d_max, wc)) return false;
    }
    return true;
  }
  static double volume(const Granule& g) { return g.volume; }
  void add(dem::System& sys, const Granule& pl, const dem::Vec3& x, const dem::Quat& q, FeedState& st,
           FeedHeat* heat, bool from_feed) {
    const auto n = static_cast<int>(pl.shape.offset.size());
    const long long id = st.next_id;
    sys.add_body(id, src.material, pl.shape, x, q);
    if (heat) heat->add_granule(id, pl.shape.mass, from_feed, n);
    st.next_id += n;
    st.entered.insert(st.entered.end(), static_cast<size_t>(n), from_feed ? sys.time() : -1.0);
  }
};

// fill_channel for a kind of granule: random sequential addition, the granules (pellets: by their bounding
// spheres) free of each other in a FillGrid and clear of every wall; a pellet's orientation is drawn at every
// try.
template <class Kind>
void fill_channel_with(Kind kind, dem::System& sys, const ScrewBarrelGeometry& geo, const FillChannel& ch,
                       FeedState& st, FeedHeat* heat) {
  GranuleSource& src = kind.src;
  const double Rb = ch.bore_radius, Rs = ch.root_radius, z_out = ch.z_out;
  const double d_max = src.d_max;
  dem::NormalSampler& places = src.places;
  FillGrid grid(Rb, z_out, src.extent_max());  // of bounding spheres (d_max for spheres)
  const double target = 0.45 * ch.area * z_out;
  const long long tries = static_cast<long long>(100.0 * target / kind.reference_volume());
  double volume = 0.0;
  WallContacts wc;
  typename Kind::Granule g = kind.next();
  for (long long a = 0; a < tries && volume < target; ++a) {
    const double r = Kind::bound(g);
    const double rho = std::sqrt(Rs * Rs + (Rb * Rb - Rs * Rs) * places.uniform());
    const double th = 2 * kPi * places.uniform();
    const dem::Vec3 x{rho * std::cos(th), rho * std::sin(th), r + (z_out - 2 * r) * places.uniform()};
    const dem::Quat q = kind.orientation();
    if (!grid.is_free(x, r, 0.01 * d_max) || !kind.clear_of_walls(geo, ch, g, x, rho, q, wc)) continue;
    grid.add(x, r);
    volume += Kind::volume(g);
    kind.add(sys, g, x, q, st, heat, false);
    g = kind.next();
  }
}

// The compacted fill for a kind of granule: layers of granules on coaxial cylinders between root and bore,
// each a net of spacing a = 1.01 d (d: the largest bounding diameter) around (the same number of nodes in
// every layer) and along the axis, every other layer shifted by half a spacing both ways, so that
// neighbours in adjacent layers are at least a apart when the layers are a/sqrt(2) apart:
// n = 1 + floor((h - a) / (a / sqrt 2)) layers over the channel depth h, evenly spaced. Every node clear of
// the flight, the end plate and the granules placed before it (the loose fill's tests) takes a granule,
// its size drawn as for the loose fill. Measured on the 30 mm stand (3 mm granules, h = 5.5 mm, two
// layers): 2771 granules in the channel, solid fraction 0.32-0.37 by segment, against 1544 and 0.19-0.21
// for the loose fill (feed_section.segments[].solid_fraction).
template <class Kind>
void compact_channel_with(Kind kind, dem::System& sys, const ScrewBarrelGeometry& geo, const FillChannel& ch,
                          FeedState& st, FeedHeat* heat) {
  GranuleSource& src = kind.src;
  const double Rb = ch.bore_radius, Rs = ch.root_radius, z_out = ch.z_out;
  const double a = 1.01 * src.extent_max(), r_node = 0.5 * a;
  const double h = Rb - Rs - 0.02 * src.d_max;  // the loose fill's margins at root and bore
  if (!(h >= a)) return;                        // no room for a layer
  const int layers = 1 + static_cast<int>(std::floor((h - a) / (a / std::sqrt(2.0))));
  const double gap = layers > 1 ? (h - a) / (layers - 1) : 0.0;
  WallContacts wc;
  FillGrid grid(Rb, z_out, src.extent_max());  // the layers' nets do not match exactly: overlaps are skipped
  // the same number of nodes around in every layer (the innermost layer's: chords >= a), so that the odd
  // layers' nodes sit between the even layers' ones
  const double rho0 = Rs + 0.01 * src.d_max + r_node;
  const int around = static_cast<int>(std::floor(kPi / std::asin(std::min(1.0, a / (2 * rho0)))));
  for (int k = 0; k < layers; ++k) {
    const double rho = rho0 + k * gap;
    const double shift = k % 2 ? 0.5 : 0.0;
    for (double z = r_node + shift * a; z <= z_out - r_node; z += a)
      for (int j = 0; j < around; ++j) {
        const double th = 2 * kPi * (j + shift) / around;
        const dem::Vec3 x{rho * std::cos(th), rho * std::sin(th), z};
        const typename Kind::Granule g = kind.next();
        const dem::Quat q = kind.orientation();
        const double r = Kind::bound(g);
        if (!grid.is_free(x, r, 0.01 * src.d_max) || !kind.clear_of_walls(geo, ch, g, x, rho, q, wc))
          continue;
        grid.add(x, r);
        kind.add(sys, g, x, q, st, heat, false);
      }
  }
}

// flood_feed for a kind of granule: at random places in the layer, wherever the granule (pellets: its
// bounding sphere) is free of every sphere near the layer and of the granules inserted so far; a pellet's
// orientation is drawn once it is placed.
template <class Kind>
void flood_feed_with(Kind kind, dem::System& sys, const HopperLayer& layer, FeedState& st, FeedHeat* heat) {
  GranuleSource& src = kind.src;
  const double half_w = layer.half_width, L_open = layer.length, y_insert = layer.y;
  const double d_max = src.d_max, ext = src.extent_max();  // ext: d_max for spheres
  if (2.0 * half_w < ext * 1.05 || L_open < ext * 1.05) return;
  const auto& p = sys.particles();
  std::vector<dem::Vec3> near;  // spheres high enough to touch the insertion layer, then the new granules
  std::vector<double> near_r;
  for (size_t i = 0; i < p.size(); ++i)
    if (p.x[i].y > y_insert - 1.5 * ext) near.push_back(p.x[i]), near_r.push_back(p.radius[i]);
  for (int a = 0; a < layer.attempts; ++a) {
    const typename Kind::Granule g = kind.next();
    const double r = Kind::bound(g);
    const double x = -half_w + r + (2.0 * (half_w - r)) * src.places.uniform();
    const double z = r + (L_open - 2.0 * r) * src.places.uniform();
    const dem::Vec3 at{x, y_insert, z};
    bool free = true;
    for (size_t k = 0; k < near.size() && free; ++k) {
      const dem::Vec3 d = at - near[k];
      const double rs = r + near_r[k] + 0.01 * d_max;
      free = dot(d, d) >= rs * rs;
    }
    if (!free) continue;
    const dem::Quat q = kind.orientation();
    kind.add(sys, g, at, q, st, heat, true);
    near.push_back(at), near_r.push_back(r);
    ++st.inserted;
  }
}

}  // namespace

void fill_channel(dem::System& sys, const ScrewBarrelGeometry& geo, const FillChannel& ch, GranuleSource& src,
                  FeedState& st, FeedHeat* heat) {
  if (src.pellet)
    fill_channel_with(Pellets{src}, sys, geo, ch, st, heat);
  else
    fill_channel_with(Spheres{src}, sys, geo, ch, st, heat);
}

void compact_channel(dem::System& sys, const ScrewBarrelGeometry& geo, const FillChannel& ch,
                     GranuleSource& src, FeedState& st, FeedHeat* heat) {
  if (src.pellet)
    compact_channel_with(Pellets{src}, sys, geo, ch, st, heat);
  else
    compact_channel_with(Spheres{src}, sys, geo, ch, st, heat);
}

HopperLayer hopper_layer(double bore_radius, double fill_level, double half_width, double length,
                         double d_max) {
  const double hopper_area = 2.0 * half_width * length;
  return {.half_width = half_width,
          .length = length,
          .y = bore_radius + fill_level - 0.5 * d_max,
          .attempts = std::max(8, static_cast<int>(4.0 * hopper_area / (d_max * d_max)))};
}

void flood_feed(dem::System& sys, const HopperLayer& layer, GranuleSource& src, FeedState& st,
                FeedHeat* heat) {
  if (src.pellet)
    flood_feed_with(Pellets{src}, sys, layer, st, heat);
  else
    flood_feed_with(Spheres{src}, sys, layer, st, heat);
}

}  // namespace gt::feed
