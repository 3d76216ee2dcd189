// SPDX-License-Identifier: MIT
// Heat in a feed-section run (docs/coupled-heat.md). One lumped node per granule, the steel barrel as an
// (r, z) finite-volume model with its cooling channel (thermal/barrel.hpp), the screw (adiabatic by
// default, thermal/screw.hpp), virtual thermocouples. The coupling, every window:
//   1. collect: each contact's dissipated energy since the last collection (the exact DEM measure)
//      becomes heat where it happened: 1/2-1/2 between two granules; between a granule and the barrel
//      (or a conducting screw) by thermal effusivity (docs/physics/heat.md#friction-heat-partition), the
//      wall's share into the bore cell (screw node) at the contact's axial position; against the end plate,
//      the hopper and an adiabatic screw all of it stays in the granule. Collections happen at every contact
//      sample of the feed run, so no dissipation is counted twice or missed (except that of granules removed
//      between two collections: reported as `dissipation_not_collected_J`);
//   2. conductances of the contacts touching at the window's end (Batchelor-O'Brien, plastic contact
//      radius) connect granules to each other, to the bore cells and to the screw;
//   3. the network advances over the window (CVODES; sources = collected energy / window length);
//   4. the thermocouples read the barrel field (with their sensor lag).
// Granules carry their temperature: inserted granules start at the feed temperature, removed ones
// leave with theirs (and their enthalpy is booked as carried out by the network). A multi-sphere pellet
// is one node (keyed by its first sphere's id); each of its spheres' contacts heats and conducts into it.
// During the measurement window it also gathers, per barrel slice, what the bridge to the thermal steady
// state needs (heat_bridge.hpp): granule and wall heat sources, time-averaged conductances, hold-up.
#pragma once

#include <iosfwd>
#include <memory>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/dem/system.hpp"
#include "granutherm/io/json.hpp"
#include "granutherm/thermal/barrel.hpp"
#include "granutherm/thermal/contact_conductance.hpp"
#include "granutherm/thermal/heat_partition.hpp"
#include "granutherm/thermal/integrator.hpp"
#include "granutherm/thermal/material.hpp"
#include "granutherm/thermal/network.hpp"
#include "granutherm/thermal/screw.hpp"
#include "granutherm/thermal/thermocouple.hpp"

namespace gt::coupling {

/// Where things are in the feed run (lab frame, axis z from the closed end).
struct FeedHeatGeometry {
  double bore_radius = 0.0, root_radius = 0.0;
  double barrel_length = 0.0;  ///< [m] the screw's length: the barrel's thermal model spans [0, L]
  double outlet_z = 0.0;       ///< [m] granules past it have left
  int barrel_wall = -1, root_wall = -1, flight_wall = -1;  ///< DEM wall indices
};

/// What the bridge needs from the measurement window, per barrel slice (sums over the window).
struct SliceStatistics {
  double window_s = 0.0;
  std::vector<double> granule_heat_J;       ///< friction heat that stayed in granules
  std::vector<double> barrel_heat_J;        ///< the barrel's share (into its bore cell)
  std::vector<double> screw_heat_J;         ///< a conducting screw's share
  std::vector<double> barrel_G_s;           ///< ∫ Σ G(granule-bore) dt [J/K]
  std::vector<double> screw_G_s;            ///< ∫ Σ G(granule-screw) dt [J/K]
  std::vector<double> granule_mass_s;       ///< ∫ hold-up mass dt [kg s] (granules inside the bore)
  std::vector<double> granule_mass_T_s;     ///< ∫ Σ m T dt [kg K s]
  std::vector<double> contact_T_barrel_Gs;  ///< ∫ Σ G T_granule dt of bore contacts [J]
};

/// Temperatures of the outlet granules [K] are given back by remove_granule.
class FeedHeat {
 public:
  FeedHeat(const config::ResolvedCase& c, const FeedHeatGeometry& g);
  ~FeedHeat();

  /// A granule joins: the initial fill at the initial temperature, the hopper's at the feed temperature.
  /// A pellet of n spheres (ids id .. id + n - 1) is one node, keyed by its first sphere's id: the contacts
  /// of any of its spheres map to it.
  void add_granule(long long id, double mass, bool from_feed, int spheres = 1);
  /// A granule leaves (a pellet: by its first sphere's id); its temperature [K], with the heat collected
  /// for it in the current window.
  double remove_granule(long long id);

  /// Step 1: books every contact's dissipation since the last reset (the caller resets it after).
  void collect(const dem::System& sys);
  /// Steps 2-4 for the window ending now (call right after collect). Statistics gathered if measuring.
  void advance(const dem::System& sys, bool measuring);
  /// Starts the measurement window's statistics and energy terms.
  void start_measuring();
  /// A warm start at simulated time t (the heat starts there, before the first window).
  void start_at(double t) { t_ = t; }

  double interval_s() const { return interval_; }
  double feed_temperature_K() const { return T_feed_; }
  double initial_temperature_K() const { return T_init_; }
  /// Temperature [K] per sphere index of `sys` (for frames): a pellet's spheres carry its temperature.
  std::vector<double> sphere_temperatures(const dem::System& sys) const;
  double granule_temperature_K(long long id) const;  ///< by any of its spheres' ids
  double mean_granule_temperature_K() const;         ///< mass-weighted over the granules in the machine
  const thermal::EnthalpyCurve& granule_curve() const { return net_.curve(granule_curve_); }

  thermal::ThermalNetwork& network() { return net_; }
  const thermal::Barrel& barrel() const { return *barrel_; }
  const thermal::Thermocouples& thermocouples() const { return *tc_; }
  const std::vector<thermal::ThermocouplePair>& pairs() const { return pairs_; }
  const thermal::BarrelSpec& barrel_spec() const { return barrel_spec_; }
  const thermal::ScrewSpec& screw_spec() const { return screw_spec_; }
  const thermal::Material& granule_material() const { return granule_mat_; }
  const SliceStatistics& statistics() const { return stats_; }
  const FeedHeatGeometry& geometry() const { return geo_; }
  /// The energy account since the start, and the heat flows over the measurement window [W]:
  /// into the barrel through the bore, into the screw, to the coolant, to the room.
  thermal::EnergyAccount account() { return integ_->energy_account(); }
  struct WindowFlows {
    double bore_W = 0.0, screw_W = 0.0, coolant_W = 0.0, ambient_W = 0.0, barrel_storage_W = 0.0;
    double granule_storage_W = 0.0;  ///< d/dt of the enthalpy of the granules in the machine
  };
  WindowFlows window_flows();
  /// The summary's heat block of the DEM run itself (temperatures, heat split, the network's account).
  io::Json summary();
  double dissipation_collected_J() const { return collected_; }

  /// Checkpoint (feed_heat_checkpoint.cpp; the feed checkpoint writes it after its FEED part): the network,
  /// the integrator's account, the thermocouples' lag state and every member below that changes during a
  /// run, as raw bytes (bit-exact). restore_checkpoint runs on a FeedHeat built for the same case and not yet
  /// advanced; the run then continues bit-identically. Throws CheckpointError; after one, discard *this.
  void save_checkpoint(std::ostream& out);
  void restore_checkpoint(std::istream& in);

 private:
  thermal::NodeId node_of(long long id) const;
  double wall_share(const thermal::Material& wall, double T) const;
  double granule_enthalpy_above_feed() const;  // sum m (h(T) - h(T_feed)) of the granules in the machine [J]
                                               // // the wall's part of a contact's heat

  FeedHeatGeometry geo_;
  double interval_ = 0.0, T_init_ = 0.0, T_feed_ = 0.0;
  thermal::ThermalNetwork net_;
  thermal::Material granule_mat_, barrel_mat_, screw_mat_;
  thermal::ContactConductanceModel conductance_;
  thermal::HeatPartition partition_;
  double yield_granule_ = 0.0, yield_barrel_ = 0.0, yield_screw_ = 0.0;
  int granule_curve_ = 0, granule_account_ = 0, screw_account_ = 0, screw_group_ = -1;
  thermal::BarrelSpec barrel_spec_;
  thermal::ScrewSpec screw_spec_;
  std::unique_ptr<thermal::Barrel> barrel_;
  std::unique_ptr<thermal::Screw> screw_;
  std::unique_ptr<thermal::Thermocouples> tc_;
  std::vector<thermal::ThermocouplePair> pairs_;
  std::vector<thermal::NodeId> node_;                       // by granule id (kNoNode: not in the machine)
  std::vector<double> mass_;                                // by granule id
  std::vector<int> spheres_;                                // by granule id: its spheres
  std::vector<long long> owner_;                            // by sphere id: its granule's id
  std::vector<double> pending_J_;                           // collected heat by node, not yet applied
  std::vector<double> pending_barrel_J_, pending_screw_J_;  // by slice
  double collected_ = 0.0, t_ = 0.0, left_with_pending_J_ = 0.0;
  // measurement window
  bool measuring_ = false;
  double t_measure_ = 0.0, barrel_E0_ = 0.0, granule_H0_ = 0.0;
  std::vector<std::pair<std::string, double>> terms0_;
  SliceStatistics stats_;
  std::unique_ptr<thermal::ThermalIntegrator> integ_;
};

}  // namespace gt::coupling
