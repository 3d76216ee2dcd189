// SPDX-License-Identifier: MIT
// The analytic screw and barrel as the engine's AnalyticWalls (screw_walls.hpp).
#include "granutherm/feed/screw_walls.hpp"

#include <Eigen/Core>

#include <array>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "granutherm/dem/system.hpp"

namespace gt::feed {

namespace {

constexpr int kSurfaceCount = static_cast<int>(SurfaceId::count);
static_assert(kSurfaceCount <= dem::AnalyticWalls::kMaxSurfaces, "neighbours' masks are 32 bits");

inline Eigen::Vector3d to_eigen(const dem::Vec3& v) {
  return {v.x, v.y, v.z};
}
inline dem::Vec3 from_eigen(const Eigen::Vector3d& v) {
  return {v.x(), v.y(), v.z()};
}

// Surfaces a contact can pass to from surface s without leaving the skin (neighbouring pieces of the
// profile, corners of the barrel); their slots are created with the reported ones, so a contact that crosses
// a Voronoi boundary between rebuilds still has a slot. Bit k = SurfaceId k.
constexpr uint32_t bit(SurfaceId s) {
  return 1u << static_cast<int>(s);
}
uint32_t neighbours(SurfaceId s) {
  using S = SurfaceId;
  const uint32_t flight = bit(S::screw_flight_flank_push) | bit(S::screw_flight_flank_trail) |
                          bit(S::screw_flight_tip) | bit(S::screw_flight_tip_edge_push) |
                          bit(S::screw_flight_tip_edge_trail) | bit(S::screw_flight_root_fillet_push) |
                          bit(S::screw_flight_root_fillet_trail) | bit(S::screw_flight_end) |
                          bit(S::screw_flight_end_edge);
  switch (s) {
    case S::barrel:
      return bit(S::barrel_groove_lip) | bit(S::hopper_edge) | bit(S::end_plate) | bit(S::barrel_flange);
    case S::barrel_flange:
      return bit(S::barrel);
    case S::barrel_groove_floor:
      return bit(S::barrel_groove_wall) | bit(S::barrel_groove_end);
    case S::barrel_groove_wall:
      return bit(S::barrel_groove_lip) | bit(S::barrel_groove_floor) | bit(S::barrel_groove_end);
    case S::barrel_groove_lip:
      return bit(S::barrel) | bit(S::barrel_groove_wall);
    case S::barrel_groove_end:
      return bit(S::barrel) | bit(S::barrel_groove_floor) | bit(S::barrel_groove_wall);
    case S::hopper_edge:
      return bit(S::barrel);
    case S::end_plate:
      return bit(S::barrel) | bit(S::screw_root) | bit(S::screw_flight_flank_push) |
             bit(S::screw_flight_flank_trail);
    case S::screw_root:
      return bit(S::screw_flight_root_fillet_push) | bit(S::screw_flight_root_fillet_trail) |
             bit(S::screw_flight_flank_push) | bit(S::screw_flight_flank_trail) | bit(S::end_plate) |
             bit(S::screw_flight_end) | bit(S::screw_flight_end_edge);
    case S::screw_flight_flank_push:
      return bit(S::screw_root) | bit(S::screw_flight_root_fillet_push) | bit(S::screw_flight_tip_edge_push) |
             bit(S::screw_flight_tip) | bit(S::screw_flight_end) | bit(S::screw_flight_end_edge) |
             bit(S::end_plate);
    case S::screw_flight_flank_trail:
      return bit(S::screw_root) | bit(S::screw_flight_root_fillet_trail) |
             bit(S::screw_flight_tip_edge_trail) | bit(S::screw_flight_tip) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge) | bit(S::end_plate);
    case S::screw_flight_tip:
      return bit(S::screw_flight_tip_edge_push) | bit(S::screw_flight_tip_edge_trail) |
             bit(S::screw_flight_flank_push) | bit(S::screw_flight_flank_trail) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_tip_edge_push:
      return bit(S::screw_flight_flank_push) | bit(S::screw_flight_tip) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_tip_edge_trail:
      return bit(S::screw_flight_flank_trail) | bit(S::screw_flight_tip) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_root_fillet_push:
      return bit(S::screw_root) | bit(S::screw_flight_flank_push) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_root_fillet_trail:
      return bit(S::screw_root) | bit(S::screw_flight_flank_trail) | bit(S::screw_flight_end) |
             bit(S::screw_flight_end_edge);
    case S::screw_flight_end:
    case S::screw_flight_end_edge:
      return flight | bit(S::screw_root);
    case S::count:
      break;
  }
  return 0;
}

}  // namespace

dem::AnalyticWalls::Partner ScrewBarrelWalls::partner(int k) const {
  switch (k) {
    case 0:
      return {"barrel", 0.0};
    case 1:
      return {"screw_root", g_.omega()};
    case 2:
      return {"screw_flight", g_.omega()};
    case 3:
      return {"end_plate", g_.screw().end_plate_turns ? g_.omega() : 0.0};
  }
  throw std::out_of_range("ScrewBarrelWalls: partner index");
}

int ScrewBarrelWalls::partner_of_surface(int s) const {
  return static_cast<int>(wall_partner(static_cast<SurfaceId>(s)));  // barrel, root, flight, end plate
}

double ScrewBarrelWalls::displacement(double phase_a, double phase_b) const {
  return g_.bore_radius() * std::abs(phase_a - phase_b);
}

// Candidate slots of one sphere: (surface, occurrence) of every query result within the skin (occurrence =
// how many earlier results have the same surface), plus occurrence 0 of the neighbouring surfaces not
// reported.
void ScrewBarrelWalls::candidates(const dem::Vec3& x, double r, double phase, double skin,
                                  dem::SlotCandidates& out) const {
  out.size = 0;
  if (!g_.may_touch(to_eigen(x), r, phase, skin)) return;
  WallContacts wc;
  g_.query(to_eigen(x), r, phase, wc, skin);
  std::array<uint8_t, kSurfaceCount> seen{};
  uint32_t reported = 0, extra = 0;
  for (const WallContact& c : wc) {
    const int k = static_cast<int>(c.surface);
    if (out.size < dem::SlotCandidates::kCapacity)
      out.surface[out.size] = static_cast<uint8_t>(k), out.occurrence[out.size] = seen[k], ++out.size;
    ++seen[k];
    reported |= 1u << k;
    extra |= neighbours(c.surface);
  }
  extra &= ~reported;
  for (int k = 0; k < kSurfaceCount && out.size < dem::SlotCandidates::kCapacity; ++k)
    if (extra & (1u << k))
      out.surface[out.size] = static_cast<uint8_t>(k), out.occurrence[out.size] = 0, ++out.size;
}

void ScrewBarrelWalls::query(const dem::Vec3& x, double radius, double phase, double skin,
                             dem::SurfaceHits& out) const {
  query_groups(x, radius, phase, skin, 7u, out);
}

int ScrewBarrelWalls::group_of_surface(int s) const {
  const SurfaceId id = static_cast<SurfaceId>(s);
  if (id == SurfaceId::screw_root) return 1;
  return partner_of_surface(s) == 2 ? 2 : 0;
}

void ScrewBarrelWalls::query_groups(const dem::Vec3& x, double radius, double phase, double skin,
                                    uint32_t groups, dem::SurfaceHits& out) const {
  WallContacts wc;
  g_.query(to_eigen(x), radius, phase, wc, skin,
           {.barrel = (groups & 1u) != 0, .root = (groups & 2u) != 0, .flight = (groups & 4u) != 0});
  out.size = wc.size;
  for (int k = 0; k < wc.size; ++k) {
    const WallContact& c = wc.items[k];
    out.items[k] = {.normal = from_eigen(c.normal),
                    .distance = c.distance,
                    .gap = c.gap,
                    .surface = static_cast<uint8_t>(c.surface)};
  }
}

std::vector<std::pair<std::string, double>> ScrewBarrelWalls::parameters() const {
  const ScrewParams& s = g_.screw();
  const GrooveParams& gr = g_.grooves();
  const HopperWindow& h = g_.window();
  return {{"screw.diameter_m", s.diameter_m},
          {"screw.channel_depth_m", s.channel_depth_m},
          {"screw.lead_m", s.lead_m},
          {"screw.flight_width_m", s.flight_width_m},
          {"screw.clearance_m", s.clearance_m},
          {"screw.tip_edge_radius_m", s.tip_edge_radius_m},
          {"screw.root_fillet_radius_m", s.root_fillet_radius_m},
          {"screw.z_start_m", s.z_start_m},
          {"screw.z_end_m", s.z_end_m},
          {"screw.flight_phase_rad", s.flight_phase_rad},
          {"screw.speed_rev_s", s.speed_rev_s},
          {"screw.right_handed", s.right_handed ? 1.0 : 0.0},
          {"screw.end_plate_turns", s.end_plate_turns ? 1.0 : 0.0},
          {"grooves.kind", static_cast<double>(gr.kind)},
          {"grooves.count", static_cast<double>(gr.count)},
          {"grooves.width_m", gr.width_m},
          {"grooves.depth_m", gr.depth_m},
          {"grooves.z_begin_m", gr.z_begin_m},
          {"grooves.z_end_m", gr.z_end_m},
          {"grooves.lead_m", gr.lead_m},
          {"grooves.phase_rad", gr.phase_rad},
          {"hopper_window.enabled", h.enabled ? 1.0 : 0.0},
          {"hopper_window.z_begin_m", h.z_begin_m},
          {"hopper_window.z_end_m", h.z_end_m},
          {"hopper_window.half_angle_rad", h.half_angle_rad},
          {"hopper_window.edge_radius_m", h.edge_radius_m},
          {"screw.omega", g_.omega()},
          {"screw.c", g_.c()},
          {"screw.root_radius", g_.root_radius()},
          {"screw.tip_radius", g_.tip_radius()},
          {"screw.bore_radius", g_.bore_radius()},
          {"screw.flight_half_axial_width", g_.flight_half_axial_width()}};
}

ScrewWalls add_screw_barrel(dem::System& sys, const ScrewBarrelGeometry& geometry,
                            std::array<int, 4> materials) {
  return add_screw_barrel(sys, std::make_shared<const ScrewBarrelWalls>(geometry), materials);
}

ScrewWalls add_screw_barrel(dem::System& sys, std::shared_ptr<const ScrewBarrelWalls> walls,
                            std::array<int, 4> materials) {
  const std::vector<int> w =
      sys.add_analytic_walls(std::move(walls), {materials[0], materials[1], materials[2], materials[3]});
  return {.barrel = w[0], .screw_root = w[1], .screw_flight = w[2], .end_plate = w[3]};
}

const ScrewBarrelGeometry* screw_geometry(const dem::System& sys) {
  const auto* walls = dynamic_cast<const ScrewBarrelWalls*>(sys.analytic_walls());
  return walls ? &walls->geometry() : nullptr;
}

}  // namespace gt::feed
