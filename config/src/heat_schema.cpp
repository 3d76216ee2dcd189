// SPDX-License-Identifier: MIT
// `heat` keys (docs/physics/heat.md, materials.md, water-bath-and-balance.md; docs/coupled-heat.md). One
// section for both scenarios: the shear bed uses the wall temperatures, a feed-section run the barrel, screw,
// thermocouples, bridge and bath.
#include "granutherm/config/heat_schema.hpp"

#include <fmt/format.h>

#include "granutherm/config/case.hpp"
#include "granutherm/config/case_schema.hpp"

namespace gt::config {

namespace u = gt::units;

namespace {

std::shared_ptr<Schema> cooling_section() {
  auto s = std::make_shared<Schema>(
      "The barrel's cooling channel, smeared around the circumference (thermal/barrel.hpp): axial bores on "
      "a pitch circle, or an annular gap. The coolant is held at a temperature.");
  s->choice("kind", {"bores", "annulus"}, "axial bores on a pitch circle, or an annular gap");
  s->quantity("pitch_diameter", u::kLength, positive(), "mm",
              "diameter of the circle through the bores' axes, or of the annulus' mid radius");
  s->integer("count", closed(1, 64), "bores: number of bores").optional();
  s->quantity("bore_diameter", u::kLength, positive(), "mm", "bores: diameter of each bore").optional();
  s->quantity("width", u::kLength, positive(), "mm", "annulus: radial width of the gap").optional();
  s->quantity("heat_transfer_coefficient", u::kHeatTransferCoeff, positive(), "W/(m^2 K)",
              "water side (docs/physics/materials.md#cooling-channel: Dittus-Boelter 3200 W/(m^2 K) for 6 mm "
              "bores at 0.5 m/s; design range 1000-10000)");
  s->temperature("coolant_temperature", "cooling water temperature (held)");
  return s;
}

std::shared_ptr<Schema> heat_barrel_section() {
  auto s = std::make_shared<Schema>(
      "The steel barrel as an axisymmetric (r, z) finite-volume model over the screw's length "
      "(thermal/barrel.hpp; material: barrel.material's `thermal` section). Heat from the granules enters "
      "at the bore cell of each contact's axial position; the hopper window is smeared around the "
      "circumference (the bore is steel all round in the thermal model).");
  s->quantity("outer_diameter", u::kLength, positive(), "mm", "outer diameter of the barrel wall");
  s->integer("radial_cells", closed(2, 64), "rings from bore to outer surface").defaults_to("8");
  s->quantity("axial_cell_length", u::kLength, positive(), "mm", "axial size of a slice (rounded to fit)")
      .defaults_to("5 mm");
  s->number("radial_growth", closed(1.0, 3.0),
            "ratio of successive ring thicknesses from the bore outwards (> 1: finer at the bore)")
      .defaults_to("1.2");
  s->number("heat_capacity_scale", open_closed(0.0, 1.0),
            "the steel's heat capacity times this factor: below 1 only to let a fully coupled run reach the "
            "thermal steady state in DEM time (validation of the bridge); the steady state does not depend "
            "on it")
      .defaults_to("1");
  s->section("cooling", cooling_section(), "cooling channel (absent: none)").optional();
  s->quantity("outer_heat_transfer_coefficient", u::kHeatTransferCoeff, non_negative(), "W/(m^2 K)",
              "outer surface to the room (free convection and radiation, order 10); 0: insulated");
  s->temperature("ambient_temperature", "room temperature around the barrel");
  return s;
}

std::shared_ptr<Schema> thermocouple_entry() {
  auto s = std::make_shared<Schema>("A thermocouple in the barrel wall.");
  s->string("name", "label in the output");
  s->quantity("z", u::kLength, non_negative(), "mm", "axial position from the closed upstream end");
  s->quantity("depth", u::kLength, positive(), "mm", "depth below the bore surface");
  s->quantity("time_constant", u::kTime, non_negative(), "s",
              "first-order sensor lag (docs/physics/materials.md#thermocouples: sheathed 1 mm type J, "
              "0.2-1 s); 0 = ideal")
      .defaults_to("0 s");
  return s;
}

std::shared_ptr<Schema> bridge_section() {
  auto s = std::make_shared<Schema>(
      "The bridge to the thermal steady state (mode: bridged): the DEM measurement window's heat sources, "
      "conductances and granule hold-up by barrel slice drive a granule stream (one cell per slice, "
      "advected at the throughput) coupled to the same barrel and screw, advanced over minutes.");
  s->quantity("max_time", u::kTime, positive(), "min", "physical time the bridge may advance at most")
      .defaults_to("60 min");
  s->quantity("step", u::kTime, positive(), "s", "time between steady-state checks and history rows")
      .defaults_to("10 s");
  s->number("steady_tolerance", open_closed(0.0, 0.1),
            "steady when the stored energy changes by less than this fraction of the heat input per unit "
            "time")
      .defaults_to("1e-4");
  return s;
}

std::shared_ptr<Schema> heat_bath_section() {
  auto s = std::make_shared<Schema>(
      "The water bath (docs/physics/water-bath-and-balance.md): the granules leaving during collect_time "
      "are poured into water.");
  s->quantity("collect_time", u::kTime, positive(), "s", "collection time (seed study: 36 s)")
      .defaults_to("36 s");
  s->quantity("water_volume", u::kVolume, positive(), "L", "water volume at water_temperature")
      .defaults_to("5 L");
  s->temperature("water_temperature", "T_w0 before the shot (0-100 degC)").defaults_to("20 degC");
  s->quantity("vessel_heat_capacity", u::kHeatCapacity, non_negative(), "J/K",
              "vessel + stirrer + sensor (docs/physics/water-bath-and-balance.md#mixing-calorimetry: a 1 kg "
              "steel bucket is about 470 J/K)")
      .defaults_to("470 J/K");
  return s;
}

}  // namespace

std::shared_ptr<Schema> heat_section() {
  auto s = std::make_shared<Schema>(
      "Heat: friction heat from every contact (exact DEM dissipation) into lumped granule temperatures, "
      "contact conduction (Batchelor-O'Brien, plastic contact radius), the partition of wall friction heat "
      "by thermal effusivity (docs/physics/heat.md). Shear bed: walls held at a temperature or adiabatic "
      "(docs/shear-bed.md). Feed section: a barrel finite-volume model with cooling and thermocouples, the "
      "screw, the water bath and the enthalpy balance (docs/coupled-heat.md). The granule and wall "
      "materials need their `thermal` sections.");
  s->temperature("initial_temperature",
                 "temperature of the granules at the start (feed section: also of barrel and screw)");
  s->temperature("bottom_wall_temperature",
                 "shear bed: bottom wall held at this temperature; absent: adiabatic")
      .optional();
  s->temperature("top_plate_temperature", "shear bed: top plate held at this temperature; absent: adiabatic")
      .optional();
  s->temperature("feed_temperature",
                 "feed section: temperature of the granules the hopper feeds; absent: initial_temperature")
      .optional();
  s->choice("mode", {"coupled", "bridged"},
            "feed section: coupled = the answers come from the DEM run alone (the barrel warms only for the "
            "simulated seconds); bridged = then the bridge advances granule stream and barrel to the thermal "
            "steady state (the test stand's answers after minutes of operation)")
      .defaults_to("bridged");
  s->section("barrel", heat_barrel_section(), "feed section: the barrel's thermal model").optional();
  s->choice("screw", {"adiabatic", "lumped", "axial"},
            "feed section: the screw as a thermal partner (thermal/screw.hpp): adiabatic (default: the feed "
            "screw is not cooled and exchanges no net heat in steady operation), one steel node, or an "
            "axial chain of steel nodes")
      .defaults_to("adiabatic");
  s->list("thermocouples", thermocouple_entry(),
          "feed section: thermocouples in the barrel wall; two at one z (two depths) make a pair whose "
          "radial heat flow is reported")
      .optional();
  s->section("bridge", bridge_section(), "feed section: the bridge to the thermal steady state")
      .defaults_to("{}");
  s->section("water_bath", heat_bath_section(), "feed section: the water bath of the outlet granules")
      .defaults_to("{}");
  return s;
}

void check_heat(const ResolvedCase& c, const std::string& /*section*/) {
  if (!c.has_section("heat")) return;
  const bool bed = c.has_section("shear_bed"), feed = c.has_section("feed_run");
  if (!bed && !feed) c.fail("heat", "heat is modelled in shear-bed and feed-section (`feed_run`) cases");
  std::vector<std::string> walls;
  if (bed) {
    walls = {"shear_bed.wall_material"};
    for (const std::string k : {"heat.feed_temperature", "heat.barrel", "heat.thermocouples"})
      if (c.has(k) || c.has_section(k)) c.fail(k, "applies to feed-section runs, not to the shear bed");
  }
  if (feed) {
    walls = {"barrel.material", "screw.material"};
    for (const std::string k : {"heat.bottom_wall_temperature", "heat.top_plate_temperature"})
      if (c.has(k)) c.fail(k, "applies to the shear bed, not to feed-section runs");
    if (!c.has_section("heat.barrel")) c.fail("heat", "a feed-section run with heat needs `heat.barrel`");
    const double Rb = 0.5 * c.si("screw.diameter") + c.si("screw.flight_clearance");
    const double Ro = 0.5 * c.si("heat.barrel.outer_diameter");
    if (!(Ro > Rb))
      c.fail("heat.barrel.outer_diameter", fmt::format("must exceed the bore diameter {:.4g} mm", 2e3 * Rb));
    if (c.has_section("heat.barrel.cooling")) {
      const std::string p = "heat.barrel.cooling";
      const double rc = 0.5 * c.si(p + ".pitch_diameter");
      const bool bores = c.text(p + ".kind") == "bores";
      const double half = bores ? (c.has(p + ".bore_diameter") ? 0.5 * c.si(p + ".bore_diameter") : 0.0)
                                : (c.has(p + ".width") ? 0.5 * c.si(p + ".width") : 0.0);
      if (bores && (!c.has(p + ".count") || !c.has(p + ".bore_diameter")))
        c.fail(p, "bores need `count` and `bore_diameter`");
      if (!bores && !c.has(p + ".width")) c.fail(p, "an annulus needs `width`");
      if (!(rc - half > Rb && rc + half < Ro))
        c.fail(p + ".pitch_diameter",
               fmt::format("the channel must lie inside the wall, between the bore ({:.4g} mm) and the outer "
                           "diameter ({:.4g} mm)",
                           2e3 * Rb, 2e3 * Ro));
    }
    for (size_t i = 0; i < c.size("heat.thermocouples"); ++i) {
      const std::string p = fmt::format("heat.thermocouples[{}]", i);
      const double r = Rb + c.si(p + ".depth");
      if (!(r < Ro))
        c.fail(p + ".depth",
               fmt::format("the sensor must sit inside the wall: depth below {:.4g} mm", 1e3 * (Ro - Rb)));
      const double L = c.si("barrel.hopper_opening_length") + c.si("barrel.length_after_hopper");
      if (!(c.si(p + ".z") <= L))
        c.fail(p + ".z", fmt::format("must lie on the barrel, 0-{:.4g} mm", 1e3 * L));
    }
  }
  std::vector<std::string> touching = {"granules.material"};
  touching.insert(touching.end(), walls.begin(), walls.end());
  for (const std::string& key : touching)
    if (c.has(key) && !c.has_section("materials." + c.text(key) + ".thermal"))
      c.fail("materials." + c.text(key), "heat needs this material's `thermal` section");
  // Contact conduction sizes every contact by its plastic radius a = sqrt(F_n/(3 pi Y)), whatever the
  // normal law (coupling/src/bed_heat.cpp, feed_heat.cpp): Hertz-Mindlin needs Y here, and only here.
  for (const std::string& key : touching)
    if (c.has(key) && !c.has("materials." + c.text(key) + ".yield_strength"))
      c.fail("materials." + c.text(key) + ".yield_strength",
             fmt::format("heat needs yield_strength for material '{}': contact conduction uses the plastic "
                         "contact radius a = sqrt(F_n/(3 pi Y)) with Y the smaller of the pair's "
                         "(docs/physics/heat.md#contact-conduction); give it with its source",
                         c.text(key)));
}

}  // namespace gt::config
