# A base for the generated bad-input test (tests/config/test_bad_input.cpp): cases/measured_example.yaml with
# the granule's thermal properties as tables.
# ILLUSTRATIVE NUMBERS, NOT A MEASUREMENT.
# An example MEASURED.yaml for `granutherm balance`: the layout of the seed study's test stand
# (30 mm extruder, feed section with thermocouples at 3 axial positions x 2 depths, granules
# collected for 36 s into 5 L of water), with made-up but plausible values chosen to be mutually
# consistent within a few per cent (docs/physics/sanity-bounds.md). Replace every value with your own
# data.
measurement:
  name: illustrative-PA6-150rpm-100bar
  description: >-
    Illustrative values only (not measured): PA6 at 150 rpm, 100 bar, 49 kg/h; the balance
    closes to a few per cent by construction of these numbers.

granule:
  thermal:
    specific_heat_table:
      temperatures: [20 degC, 100 degC]
      values: [1600 J/(kg K), 2100 J/(kg K)]
    thermal_conductivity_table:
      temperatures: [20 degC, 100 degC]
      values: [0.25 W/(m K), 0.24 W/(m K)]
  feed_temperature: 22 degC
  bulk_density: 700 kg/m^3       # PA6 pellets 650-750 kg/m^3 (docs/physics/materials.md#bulk-density)

operating_point:
  screw_speed: 150 rpm
  torque: 60 N m                 # feed-section torque -> P_D = 942 W
  back_pressure: 100 bar
  mass_flow: 49 kg/h

bath:
  collect_time: 36 s
  granule_mass: 0.490 kg         # weighed after the shot
  water_volume: 5 L              # filled at water_temperature
  water_temperature: 20.00 degC
  vessel_heat_capacity: 470 J/K  # glass basin + stirrer + probe (calibration shot)
  heat_loss: 0 J                 # no cooling-curve correction applied
  mixing_temperature: 20.72 degC
  uncertainty:                   # standard uncertainties
    mixing_temperature: 0.02 K   # calibrated Pt100, differential reading
    water_temperature: 0.02 K
    water_mass: 5 g
    granule_mass: 1 g
    vessel_heat_capacity: 50 J/K
    heat_loss: 30 J

barrel:
  bore_diameter: 30 mm
  thermal_conductivity: 40 W/(m K)   # low-alloy nitriding steel (docs/physics/materials.md#steel)
  z_start: 0 mm                  # start of the hopper opening
  z_end: 270 mm                  # 90 mm opening + 6 D of screw

thermocouple_pairs:
  - name: TC1
    z: 45 mm
    inner_depth: 5 mm
    outer_depth: 15 mm
    inner_temperature: 31.4 degC
    outer_temperature: 30.2 degC
  - name: TC2
    z: 135 mm
    inner_depth: 5 mm
    outer_depth: 15 mm
    inner_temperature: 34.6 degC
    outer_temperature: 32.5 degC
  - name: TC3
    z: 225 mm
    inner_depth: 5 mm
    outer_depth: 15 mm
    inner_temperature: 38.3 degC
    outer_temperature: 35.5 degC

screw:
  heat_flow_into_screw: 0 W      # uncooled screw, taken adiabatic
