# validation/blockflow: the block-flow stall threshold against the DEM (validation/blockflow/run.py).
#
# What: the tiny 30 mm test screw of tests/data/cases/tiny_screw.yaml (h 5.5 mm, square pitch, 20 mm hopper
# opening, 4 mm PA6 spheres) with two leads (60 mm) of screw after the opening, a block_flow section, four
# axial segments per lead for the barrel-stress profile, and 0.6 s simulated (3 revolutions; measured over the
# last 0.3 s). run.py sweeps the granule-barrel friction with the granule-screw friction fixed at 0.1, at a
# near-zero and at a 1 bar back pressure (--set), and compares where the DEM stops conveying with the
# block-flow stall check (B_max, the largest pressure ratio over the conveying length).
# Why this case: the smallest screw that has a conveying length of its own after the opening; the stall
# threshold is where the plug assumption is strongest (full channel, zero output).
# Cost: about 1.05e8 particle-steps per run (about 360 granules, 3.4e5 steps): 45-70 s on one core; the study runs
# 13 of them (measured: 1.35e9 particle-steps, 9-14 min of one core).
# Known violation of the block-flow assumptions: 4 mm granules in a 5.5 mm channel are one to two layers, not
# a continuum plug (see the study page).
case:
  name: blockflow_stall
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
  length_after_hopper: 60 mm     # two leads of conveying length
outlet:
  back_pressure: 0.01 bar
  zone_length: 10 mm
hopper:
  material: barrel_steel
  height: 10 mm
  fill_level: 8 mm
feed_run:
  duration: 0.6 s
  measure_after: 0.3 s
  initial_fill: channel
block_flow:
  bulk_density: 620 kg/m^3        # poured PA6 granules (as cases/quickstart.yaml)
  stress_ratio: 1
  intake_pressure: 0.01 bar       # run.py sets it per series

numerics:
  feed:
    pressure_ramp_time: 5 ms
    zone_full_solid_fraction: 0.3   # the gate opens early, so that it conveys within 0.2 s
    sample_interval: 1 ms
    segments_per_lead: 4            # 7.5 mm segments: the axial barrel-stress profile
output:
  frame_interval: 20 ms
  timeseries_interval: 1 ms
