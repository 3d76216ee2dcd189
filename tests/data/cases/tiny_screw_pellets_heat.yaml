# tiny_screw_heat.yaml with multi-sphere cylinder pellets (L/D 1, spheres on the axis, docs/multisphere.md) instead of
# spheres: tests/feed/test_feed_run.cpp and tests/coupling/test_feed_heat.cpp (pellets).
# tiny_screw.yaml with heat (tests/coupling/test_feed_heat.cpp): PA6 and steel thermal data from the
# built-in library, a 70 mm barrel cooled by 8 bores at 20 degC, two thermocouple pairs, 1 ms heat windows.
# A tiny feed section for the tests: the 30 mm screw (h 5.5 mm, square pitch) with a 20 mm hopper opening,
# one lead after it and 4 mm granules, against a very low back pressure so that it conveys within 0.2 s (0.2 s ~ 8 s wall time).
case:
  name: tiny_screw_pellets_heat
materials:
  PA6:
    density: 1150 kg/m^3
    shear_modulus: 600 MPa
    poisson_ratio: 0.43
    yield_strength: 70 MPa
    thermal:
      library: PA6
  barrel_steel:
    density: 7850 kg/m^3
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
    yield_strength: 800 MPa
    thermal:
      library: steel
  screw_steel:
    density: 7850 kg/m^3
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
    yield_strength: 800 MPa
    thermal:
      library: steel
interactions:
  - between: [PA6, PA6]
    restitution: 0.65
    sliding_friction: 0.5
    rolling_friction: 0.01
  - between: [PA6, barrel_steel]
    restitution: 0.75
    sliding_friction: 0.4
    rolling_friction: 0.01
  - between: [PA6, screw_steel]
    restitution: 0.75
    sliding_friction: 0.1
    rolling_friction: 0.01
granules:
  material: PA6
  shape: cylinder
  diameter: 4 mm
  length_ratio: 1
  diameter_sd: 2.5 %
  diameter_limit: 5 %
contact:
  normal_law: hysteretic
gravity: 9.81 m/s^2
screw:
  diameter: 30 mm
  channel_depth: 5.5 mm
  lead: 30 mm
  flight_width: 3 mm
  flight_clearance: 0.1 mm
  flight_edge_radius: 0.3 mm
  root_fillet_radius: 1 mm
  speed: 300 rpm
  material: screw_steel
barrel:
  material: barrel_steel
  hopper_opening_length: 20 mm
  hopper_opening_angle: 90 deg
  length_after_hopper: 30 mm
outlet:
  back_pressure: 0.001 bar   # pellets: at 0.01 bar the first one leaves only at 0.22 s
  zone_length: 10 mm
hopper:
  material: barrel_steel
  height: 10 mm
  fill_level: 8 mm
feed_run:
  duration: 0.2 s
  measure_after: 0.1 s
  initial_fill: channel
numerics:
  coupling_interval: 1 ms
  feed:
    pressure_ramp_time: 5 ms
    zone_full_solid_fraction: 0.3   # the gate opens early, so that it conveys within 0.2 s
    sample_interval: 1 ms
output:
  frame_interval: 20 ms
  timeseries_interval: 1 ms
heat:
  initial_temperature: 20 degC
  feed_temperature: 20 degC
  barrel:
    outer_diameter: 70 mm
    cooling:
      kind: bores
      pitch_diameter: 50 mm
      count: 8
      bore_diameter: 6 mm
      heat_transfer_coefficient: 3000 W/(m^2 K)
      coolant_temperature: 20 degC
    outer_heat_transfer_coefficient: 10 W/(m^2 K)
    ambient_temperature: 20 degC
  thermocouples:
    - {name: TC1_in, z: 25 mm, depth: 3 mm}
    - {name: TC1_out, z: 25 mm, depth: 9 mm}
    - {name: TC2_in, z: 45 mm, depth: 3 mm}
    - {name: TC2_out, z: 45 mm, depth: 9 mm}
