// SPDX-License-Identifier: MIT
// The analytic screw and barrel (screw_geometry.hpp) as the DEM engine's AnalyticWalls (dem/hooks.hpp):
// four partner walls, one per WallPartner (barrel incl. grooves and hopper rim, screw root, screw flight,
// end plate), the screw angle phi = omega t as the phase, and the slots a granule needs at a rebuild
// (every surface within the skin, and its neighbouring pieces of the profile). Lab frame of the geometry =
// world frame (screw axis = z through the origin).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "granutherm/dem/hooks.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/feed/screw_geometry.hpp"

namespace gt::feed {

/// Wall indices of the screw-and-barrel partners in the System (add_screw_barrel).
struct ScrewWalls {
  int barrel = -1, screw_root = -1, screw_flight = -1, end_plate = -1;
};

class ScrewBarrelWalls final : public dem::AnalyticWalls {
 public:
  explicit ScrewBarrelWalls(ScrewBarrelGeometry geometry) : g_(std::move(geometry)) {}
  const ScrewBarrelGeometry& geometry() const { return g_; }

  int surface_count() const override { return static_cast<int>(SurfaceId::count); }
  int partner_count() const override { return 4; }
  Partner partner(int k) const override;
  int partner_of_surface(int s) const override;
  /// The screw's turn at `time`: omega t plus the offset of a warm start at another speed (continuous
  /// there: set_phase_offset before the first step).
  double phase(double time) const override { return g_.omega() * time + phase_offset_; }
  double phase_offset() const { return phase_offset_; }
  void set_phase_offset(double rad) { phase_offset_ = rad; }
  /// The screw's surfaces (and a turning end plate) move at most R_bore |phi_a - phi_b|.
  double displacement(double phase_a, double phase_b) const override;
  void candidates(const dem::Vec3& x, double radius, double phase, double skin,
                  dem::SlotCandidates& out) const override;
  void query(const dem::Vec3& x, double radius, double phase, double skin,
             dem::SurfaceHits& out) const override;
  /// Groups: 0 the barrel's surfaces (bore, grooves, hopper rim, end plate, flange), 1 the screw's root,
  /// 2 the flight (flanks, tip, edges, fillets, end face and rim: the costly part of a query).
  int group_count() const override { return 3; }
  int group_of_surface(int s) const override;
  void query_groups(const dem::Vec3& x, double radius, double phase, double skin, uint32_t groups,
                    dem::SurfaceHits& out) const override;
  std::vector<std::pair<std::string, double>> parameters() const override;

 private:
  ScrewBarrelGeometry g_;
  double phase_offset_ = 0.0;  // [rad]
};

/// Adds the analytic screw and barrel to `sys` with materials {barrel, root, flight, end plate}; the screw
/// turns with the geometry's omega. Once per System, before the first step.
ScrewWalls add_screw_barrel(dem::System& sys, const ScrewBarrelGeometry& geometry,
                            std::array<int, 4> materials);
/// The same with a provider the caller keeps (a warm start sets its phase offset before the first step).
ScrewWalls add_screw_barrel(dem::System& sys, std::shared_ptr<const ScrewBarrelWalls> walls,
                            std::array<int, 4> materials);

/// The screw geometry of a System that has one (add_screw_barrel), else nullptr.
const ScrewBarrelGeometry* screw_geometry(const dem::System& sys);

}  // namespace gt::feed
