// SPDX-License-Identifier: MIT
#include "granutherm/coupling/dem_from_case.hpp"

#include <fmt/format.h>

#include <limits>

#include "granutherm/dem/packing.hpp"

namespace gt::coupling {

DemMaterials read_dem_materials(const config::ResolvedCase& c) {
  DemMaterials out;
  for (const auto& name : c.names("materials")) {
    const std::string p = "materials." + name;
    dem::Material m;
    m.name = name;
    m.density = c.si(p + ".density");
    m.shear_modulus = c.si(p + ".shear_modulus");
    m.poisson_ratio = c.si(p + ".poisson_ratio");
    // Only the hysteretic law uses Y (its K1), and the cross-checks require it for every touching material
    // then; without one the plastic limit is infinite: Hertz-Mindlin never reads it, and the table refuses 0.
    m.yield_strength =
        c.has(p + ".yield_strength") ? c.si(p + ".yield_strength") : std::numeric_limits<double>::infinity();
    out.index[name] = out.table.add(m);
  }
  for (size_t i = 0; i < c.size("interactions"); ++i) {
    const std::string p = fmt::format("interactions[{}]", i);
    const auto& pair = c.words(p + ".between");
    dem::PairProperties props;
    props.restitution = c.si(p + ".restitution");
    props.friction = c.si(p + ".sliding_friction");
    props.rolling_friction = c.si(p + ".rolling_friction");
    out.table.set_pair(out.at(pair[0]), out.at(pair[1]), props);
  }
  return out;
}

dem::ContactModel read_contact_model(const config::ResolvedCase& c) {
  dem::ContactModel m;
  m.normal = c.text("contact.normal_law") == "hysteretic" ? dem::NormalLaw::hysteretic
                                                          : dem::NormalLaw::hertz_mindlin;
  m.tangential = c.text("contact.tangential_stiffness") == "mindlin" ? dem::TangentialStiffness::mindlin
                                                                     : dem::TangentialStiffness::linear;
  m.kappa = c.si("contact.tangential_stiffness_ratio");
  m.loading_factor = c.text("contact.hysteretic_loading") == "tabor" ? dem::ContactModel::kTaborLoadingFactor
                                                                     : dem::ContactModel::kEdemLoadingFactor;
  const std::string& r = c.text("contact.rolling_resistance");
  m.rolling = r == "cdt"    ? dem::RollingModel::cdt
              : r == "epsd" ? dem::RollingModel::epsd
                            : dem::RollingModel::none;
  return m;
}

dem::Guards read_guards(const config::ResolvedCase& c) {
  return {.max_overlap_fraction = c.si("numerics.dem.max_overlap_fraction"),
          .pinch_overlap_fraction = c.si("numerics.dem.pinch_overlap_fraction"),
          .max_energy_error = c.si("numerics.dem.max_energy_error")};
}

dem::SystemConfig read_system_numerics(const config::ResolvedCase& c, const dem::ContactModel& model,
                                       double dt, double d_min) {
  dem::SystemConfig cfg;
  cfg.dt = dt;
  cfg.skin = c.si("numerics.dem.neighbor_skin_fraction") * d_min;
  cfg.model = model;
  cfg.guards = read_guards(c);
  return cfg;
}

std::vector<double> read_granule_diameters(const config::ResolvedCase& c, size_t n) {
  const double mean = c.si("granules.diameter");
  return dem::truncated_normal_diameters(n, mean, c.si("granules.diameter_sd") * mean,
                                         static_cast<uint64_t>(c.integer("numerics.seed")),
                                         c.si("granules.diameter_limit"));
}

dem::ClumpTemplate read_granule_template(const config::ResolvedCase& c) {
  const std::string& shape = c.text("granules.shape");
  const double d = c.si("granules.diameter");
  const int n = c.has("granules.sphere_count") ? static_cast<int>(c.integer("granules.sphere_count")) : 0;
  if (shape == "cylinder")
    return dem::cylinder_template(d, c.si("granules.length_ratio") * d, n,
                                  c.si("numerics.multisphere.volume_tolerance"));
  if (shape == "elliptical_cylinder")
    return dem::elliptical_cylinder_template(d, c.si("granules.aspect_ratio"),
                                             c.si("granules.length_ratio") * d, n,
                                             c.si("numerics.multisphere.envelope_tolerance"));
  if (shape == "clump") {
    const auto& v = c.list("granules.clump_spheres");
    std::vector<dem::Vec3> off;
    std::vector<double> rad;
    for (size_t k = 0; k + 3 < v.size(); k += 4)
      off.push_back({v[k] * d, v[k + 1] * d, v[k + 2] * d}), rad.push_back(v[k + 3] * d);
    dem::ClumpTemplate t = dem::clump_template(off, rad);
    t.reference_diameter = d;  // the size distribution scales relative to `diameter`
    return t;
  }
  return dem::sphere_template(d);
}

}  // namespace gt::coupling
