# granutherm — the seed study's 60 mm feed section.
#
# What it is: the 60 mm screw of the seed study's simulations: D = 60 mm, h = 10.5 mm (h/D = 0.175), square
# pitch, a 180 mm hopper opening and 6 D of screw after it, 4 mm PA6-like spheres, 36 bar at the outlet.
# Operating window: 75-320 rpm (the same Pi_N range as 150-640 rpm at 30 mm), 36-164 bar.
# Why it conveys: barrel friction 0.4 against a screw at 0.1; `granutherm check` prints the block-flow
# stall check (docs/blockflow.md).
# Cost: about 20000 granules, time step 1.75e-6 s, one revolution at 150 rpm 2.3e5 steps = 4.6e9
# particle-steps, about half an hour on one core; a stationary window after 5 revolutions: several hours.
# A case for a workstation or a cluster node, not for a laptop.
case:
  name: screw_60mm
  description: >-
    Seed-study 60 mm feed section: 180 mm hopper opening, 6 D of screw, PA6-like 4 mm spheres, 36 bar.

materials:
  PA6:
    density: 1150 kg/m^3          # seed table
    shear_modulus: 600 MPa        # seed table: the real, unreduced modulus (docs/physics/seed-parameters.md#consistency-checks, Pi_N)
    poisson_ratio: 0.43           # seed table
    yield_strength: 70 MPa
    yield_strength_source: "PA6 tensile yield strength, dry, 70-80 MPa (typical datasheet range); the seed paper gives none"
    thermal:
      library: PA6
  barrel_steel:
    density: 7850 kg/m^3          # low-alloy barrel steel (docs/physics/materials.md#steel)
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
    yield_strength: 800 MPa
    yield_strength_source: "42CrMo4 quenched and tempered, R_p0.2 >= 750 MPa (EN 10083-3)"
    thermal:
      library: steel
  screw_steel:
    density: 7850 kg/m^3          # nitrided screw steel
    shear_modulus: 80 GPa
    poisson_ratio: 0.30
    yield_strength: 800 MPa
    yield_strength_source: "as the barrel steel (EN 10083-3)"
    thermal:
      library: steel

interactions:
  - between: [PA6, PA6]           # internal: seed table COR 0.65, COF 0.4-0.7, rolling 0.01
    restitution: 0.65
    sliding_friction: 0.5
    rolling_friction: 0.01
  - between: [PA6, barrel_steel]  # external: seed table COR 0.75, COF 0.1-0.4 (upper end: the barrel)
    restitution: 0.75
    sliding_friction: 0.4
    rolling_friction: 0.01
  - between: [PA6, screw_steel]   # external, lower end: a polished screw
    restitution: 0.75
    sliding_friction: 0.1
    rolling_friction: 0.01

contact:
  normal_law: hysteretic          # the seed study's EDEM hysteretic spring (Walton-Braun)

numerics:
  dem:
    time_step_fraction: 0.2       # of the Rayleigh time of the smallest sphere (seed: 20 %)

gravity: 9.81 m/s^2

granules:
  material: PA6
  shape: sphere
  diameter: 4 mm
  diameter_sd: 2.5 %
  diameter_limit: 5 %

screw:
  diameter: 60 mm
  channel_depth: 10.5 mm
  lead: 60 mm
  flight_width: 6 mm
  flight_clearance: 0.15 mm
  flight_edge_radius: 0.5 mm
  root_fillet_radius: 2 mm
  speed: 150 rpm                  # seed 75-320 rpm for D = 60 mm
  material: screw_steel

barrel:
  material: barrel_steel
  hopper_opening_length: 180 mm
  hopper_opening_angle: 90 deg
  length_after_hopper: 360 mm
  hopper_edge_radius: 0 mm        # sharp: the seed's EDEM geometry; a machined edge is broken 0.5-1 mm (validation/report/hopper_edge.md)

hopper:
  material: barrel_steel
  height: 60 mm
  fill_level: 50 mm

outlet:
  back_pressure: 36 bar
  back_pressure_by: zone         # the seed's EDEM force field; `plate`: the test stand's force-controlled plate (docs/feed-section.md)
  zone_length: 60 mm
  zone_force: limited            # grows with the zone's fill; `full` throws a loose zone's granules back (docs/feed-section.md)

feed_run:
  duration: 4 s
  measure_after: 2 s
  initial_fill: channel

block_flow:
  bulk_density: 620 kg/m^3
  stress_ratio: 1
  intake_pressure: 1 bar

output:
  frame_interval: 50 ms
  timeseries_interval: 1 ms
