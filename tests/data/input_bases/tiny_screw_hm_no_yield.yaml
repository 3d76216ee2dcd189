# tests/data/cases/tiny_screw.yaml with Hertz-Mindlin contacts and no yield strengths: the law does not need
# them (issue 18); `check` must accept it.
case:
  name: tiny_screw_hm_no_yield
materials:
  PA6:
    density: 1150 kg/m^3
    shear_modulus: 600 MPa
    poisson_ratio: 0.43
  barrel_steel:
    density: 7850 kg/m^3
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
  screw_steel:
    density: 7850 kg/m^3
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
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
  normal_law: hertz_mindlin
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
  feed:
    pressure_ramp_time: 5 ms
    zone_full_solid_fraction: 0.3   # the gate opens early, so that it conveys within 0.2 s
    sample_interval: 1 ms
output:
  frame_interval: 20 ms
  timeseries_interval: 1 ms
