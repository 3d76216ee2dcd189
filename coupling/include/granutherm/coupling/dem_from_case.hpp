// SPDX-License-Identifier: MIT
// Case file -> granular-dynamics objects: the material table with its pair properties, the contact
// model, the System's numerics and the granule size distribution. One place, so every scenario reads them
// the same way.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "granutherm/config/case.hpp"
#include "granutherm/dem/clump.hpp"
#include "granutherm/dem/material.hpp"
#include "granutherm/dem/system.hpp"

namespace gt::coupling {

struct DemMaterials {
  dem::MaterialTable table;
  std::map<std::string, int> index;  ///< case name -> table index
  int at(const std::string& name) const { return index.at(name); }
};

/// Every material of the case with every pair of `interactions` (pairs not given stay unset and are
/// rejected by the case cross-checks before they are needed).
DemMaterials read_dem_materials(const config::ResolvedCase& c);

/// contact.* -> the contact model.
dem::ContactModel read_contact_model(const config::ResolvedCase& c);

/// numerics.dem.{max_overlap_fraction, pinch_overlap_fraction, max_energy_error} -> what stops a run
/// and what is a pinch (dem/guards.hpp). A restart may change them.
dem::Guards read_guards(const config::ResolvedCase& c);

/// numerics.dem.* -> the System's numerics: the time step `dt`, the neighbor skin (a fraction of `d_min`,
/// the smallest sphere diameter), the contact model, the guards. The scenario adds box and gravity.
dem::SystemConfig read_system_numerics(const config::ResolvedCase& c, const dem::ContactModel& model,
                                       double dt, double d_min);

/// n granule diameters from granules.* (normal, truncated), reproducible from numerics.seed.
std::vector<double> read_granule_diameters(const config::ResolvedCase& c, size_t n);

/// granules.shape and its keys -> the granule template at the mean diameter (sizes scale it).
dem::ClumpTemplate read_granule_template(const config::ResolvedCase& c);

}  // namespace gt::coupling
