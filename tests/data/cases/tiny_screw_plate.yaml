# The tiny feed section of tiny_screw.yaml with the force-controlled outlet plate instead of the zone: an
# 8 mm flight-free chamber after the flight's end, the plate seated on the barrel's flange there and pushed
# upstream with 0.01 bar x the annulus (0.43 N); the channel and the chamber start filled, and the granules
# push the plate open and leave through the gap within 0.3 s (about 10 s wall time).
case:
  name: tiny_screw_plate
materials:
  PA6:
    density: 1150 kg/m^3
    shear_modulus: 600 MPa
    poisson_ratio: 0.43
    yield_strength: 70 MPa
  barrel_steel:
    density: 7850 kg/m^3
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
    yield_strength: 800 MPa
  screw_steel:
    density: 7850 kg/m^3
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
    yield_strength: 800 MPa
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
  shape: sphere
  diameter: 4 mm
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
  back_pressure: 0.01 bar
  back_pressure_by: plate
  plate:
    chamber_length: 8 mm
    max_opening: 8 mm
hopper:
  material: barrel_steel
  height: 10 mm
  fill_level: 8 mm
feed_run:
  duration: 0.3 s
  measure_after: 0.1 s
  initial_fill: channel
numerics:
  feed:
    pressure_ramp_time: 5 ms
    sample_interval: 1 ms
output:
  frame_interval: 20 ms
  timeseries_interval: 1 ms
