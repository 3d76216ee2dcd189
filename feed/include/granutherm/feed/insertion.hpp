// SPDX-License-Identifier: MIT
// How granules enter the feed-section run (feed/src/run.cpp: FeedSection::initial_fill and ::insert): the
// initial channel fill (random sequential addition) and the hopper's flood feed (overlap-free insertion at
// rest under the fill level).
// Both draw diameters and places from the run's two samplers, give each granule the next id, log its
// insertion time in the FeedState and, with heat, give it a node.
#pragma once

#include "granutherm/dem/clump.hpp"
#include "granutherm/dem/packing.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/feed/screw_geometry.hpp"
#include "granutherm/feed/state.hpp"

namespace gt::coupling {
class FeedHeat;  // coupling/feed_heat.hpp
}  // namespace gt::coupling

namespace gt::feed {

using coupling::FeedHeat;

/// Where the granules come from: their material, their diameters (normal about `d_mean` with `sd`,
/// truncated to [d_min, d_max] by rejection) and the run's samplers (`sizes`: diameters, `places`:
/// positions and orientations), which a checkpoint holds. Pellets (multi-sphere rigid bodies): `pellet`
/// is their template, built for d_mean, scaled by d / d_mean; `density` gives their mass. nullptr: spheres.
struct GranuleSource {
  int material = -1;
  double d_mean = 0.0, sd = 0.0, d_min = 0.0, d_max = 0.0;
  dem::NormalSampler& sizes;
  dem::NormalSampler& places;
  const dem::ClumpTemplate* pellet = nullptr;
  double density = 0.0;
  double next_diameter();
  /// The largest granule's extent: d_max for spheres, the diameter of a pellet's bounding sphere at d_max.
  double extent_max() const;
  /// Spheres per granule (1 for spheres); a granule takes as many ids, the first being its own.
  int spheres_per_granule() const;
};

/// The channel that the initial fill fills: between root and bore, from the closed end to the outlet plane.
struct FillChannel {
  double bore_radius = 0.0, root_radius = 0.0, z_out = 0.0;
  double area = 0.0;  ///< the channel's cross-section (flight subtracted) [m^2]
};

/// Initial fill: random sequential addition in the channel (no overlap, clear of every wall), up to a
/// solid fraction of 0.45 or until 100 tries per granule have been spent (about 0.3 is reached); a loose
/// start that the pressure compacts. The granules count as prefilled (entered < 0). Pellets: at random
/// orientations, free of each other by their bounding spheres, each of their spheres clear of every wall.
void fill_channel(dem::System& sys, const ScrewBarrelGeometry& geo, const FillChannel& ch, GranuleSource& src,
                  FeedState& st, FeedHeat* heat);

/// Compacted initial fill (`feed_run.initial_fill: compacted`): granules on a staggered lattice of layers
/// between root and bore, clear of every wall (feed/src/insertion.cpp: on the 30 mm stand 1.8 times the
/// granules of the loose fill), deterministic but for the drawn sizes.
void compact_channel(dem::System& sys, const ScrewBarrelGeometry& geo, const FillChannel& ch,
                     GranuleSource& src, FeedState& st, FeedHeat* heat);

/// The flood feed's insertion layer in the hopper: x in [-half_width, half_width], z in [0, length], at
/// height y, with `attempts` tries per feed.
struct HopperLayer {
  double half_width = 0.0, length = 0.0, y = 0.0;
  int attempts = 0;
};
/// The layer one half granule under the fill level (`fill_level` above the bore's top), with about four
/// tries per granule footprint (at least 8).
HopperLayer hopper_layer(double bore_radius, double fill_level, double half_width, double length,
                         double d_max);

/// Flood feed: granules at rest in a layer under the fill level, wherever they do not overlap (pellets: at
/// random orientations, their bounding spheres free of every sphere near the layer and of each other).
void flood_feed(dem::System& sys, const HopperLayer& layer, GranuleSource& src, FeedState& st,
                FeedHeat* heat);

}  // namespace gt::feed
