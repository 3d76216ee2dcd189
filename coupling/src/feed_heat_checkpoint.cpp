// SPDX-License-Identifier: MIT
// FeedHeat::save_checkpoint / restore_checkpoint (docs/restart.md): the heat of a feed run, written after the
// feed checkpoint's FEED part. Layout (common/checkpoint_io.hpp: raw bytes in machine order, doubles
// bit-exact): "GTFDHEAT", u32 version, u32 byte-order mark; the network ("TNET"), the integrator's account
// ("TINT"), the thermocouples ("TCPL"); "FHST" and the granule map, the pending heat, the clocks and the
// measurement window's terms and slice statistics; u64 FNV-1a hash of the part.
#include <istream>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "granutherm/common/checkpoint_io.hpp"
#include "granutherm/coupling/feed_heat.hpp"

namespace gt::coupling {

namespace {

constexpr char kHeatMagic[9] = "GTFDHEAT";
constexpr uint32_t kHeatVersion = 1;

// every member is either written below or comes from the case (geometry, materials, specs, the barrel's
// and screw's node maps, the thermocouple pairs): a member added to FeedHeat must be added here
static_assert(sizeof(FeedHeat) == 3072, "FeedHeat changed: update its checkpoint and kHeatVersion");

std::vector<std::vector<double>*> slice_vectors(SliceStatistics& s) {
  return {&s.granule_heat_J, &s.barrel_heat_J,  &s.screw_heat_J,     &s.barrel_G_s,
          &s.screw_G_s,      &s.granule_mass_s, &s.granule_mass_T_s, &s.contact_T_barrel_Gs};
}

}  // namespace

void FeedHeat::save_checkpoint(std::ostream& out) {
  ckpt::Writer w(out, kHeatMagic, kHeatVersion);
  net_.save_checkpoint(w);
  integ_->save_checkpoint(w);
  tc_->save_checkpoint(w);
  w.tag("FHST");
  w.vec(node_), w.vec(mass_), w.vec(spheres_), w.vec(owner_);
  w.vec(pending_J_), w.vec(pending_barrel_J_), w.vec(pending_screw_J_);
  w.pod(collected_), w.pod(t_), w.pod(left_with_pending_J_);
  w.boolean(measuring_);
  w.pod(t_measure_), w.pod(barrel_E0_), w.pod(granule_H0_);
  w.count(terms0_.size());
  for (const auto& [name, J] : terms0_) w.str(name), w.pod(J);
  w.pod(stats_.window_s);
  for (const std::vector<double>* v : slice_vectors(stats_)) w.vec(*v);
  w.finish("feed heat checkpoint");
}

void FeedHeat::restore_checkpoint(std::istream& in) {
  ckpt::Reader r(in, kHeatMagic, kHeatVersion, "feed heat checkpoint");
  net_.restore_checkpoint(r);
  integ_->restore_checkpoint(r);
  tc_->restore_checkpoint(r);
  r.tag("FHST");
  std::vector<thermal::NodeId> node;
  std::vector<double> mass;
  std::vector<int> spheres;
  std::vector<long long> owner;
  r.vec(node, "heat granule nodes"), r.vec(mass, "heat granule masses", node.size());
  r.vec(spheres, "heat granule spheres", node.size()), r.vec(owner, "heat sphere owners");
  for (thermal::NodeId n : node)
    if (n != thermal::kNoNode && !(n >= 0 && static_cast<size_t>(n) < net_.num_nodes()))
      r.fail("corrupted data: a granule's thermal node");
  std::vector<double> pending, pending_barrel, pending_screw;
  r.vec(pending, "heat pending"), r.vec(pending_barrel, "heat pending barrel", pending_barrel_J_.size());
  r.vec(pending_screw, "heat pending screw", pending_screw_J_.size());
  const double collected = r.pod<double>("heat clocks"), t = r.pod<double>("heat clocks");
  const double left_with_pending = r.pod<double>("heat clocks");
  const bool measuring = r.boolean("heat measuring");
  const double t_measure = r.pod<double>("heat window"), barrel_E0 = r.pod<double>("heat window");
  const double granule_H0 = r.pod<double>("heat window");
  const uint64_t nt = r.count("heat window terms");
  if (nt > 4096) r.fail("corrupted data: count of heat window terms");
  std::vector<std::pair<std::string, double>> terms0;
  for (uint64_t k = 0; k < nt; ++k) {
    std::string name = r.str("heat window term");
    terms0.emplace_back(std::move(name), r.pod<double>("heat window term"));
  }
  SliceStatistics stats;
  stats.window_s = r.pod<double>("heat slice statistics");
  for (std::vector<double>* v : slice_vectors(stats)) r.vec(*v, "heat slice statistics");
  r.finish();
  node_ = std::move(node), mass_ = std::move(mass), spheres_ = std::move(spheres), owner_ = std::move(owner);
  pending_J_ = std::move(pending), pending_barrel_J_ = std::move(pending_barrel);
  pending_screw_J_ = std::move(pending_screw);
  collected_ = collected, t_ = t, left_with_pending_J_ = left_with_pending;
  measuring_ = measuring, t_measure_ = t_measure, barrel_E0_ = barrel_E0, granule_H0_ = granule_H0;
  terms0_ = std::move(terms0);
  stats_ = std::move(stats);
}

}  // namespace gt::coupling
