# validation/pellet_shape — elliptical pellets (elliptical_cylinder, a/b 1.25, 2b 3.7133 mm, L/D 1)
#
# What: one of the two cases of validation/pellet_shape/run.py (round.yaml, elliptical.yaml): the same reduced
# 30 mm feed section with multi-sphere pellets, identical except `granules` (run.py checks that). Round:
# `cylinder`, d = 4 mm, L/D 1 (2 spheres on the axis). Elliptical: `elliptical_cylinder`, a/b = 1.25, minor
# axis 2b = 3.7133 mm = 4 mm / 1.25^(1/3) so that the pellet volume and mass equal the round one's
# (pi a b L = pi d^2 L/4, L = L/D x 2b; 57.8 mg both), L/D 1 on the minor axis (2 layers of 5 spheres).
# Why: the seed paper's VALIDATION section explains the under-predicted drive power of its cylindrical HDPE
# points by round simulated cylinders that "unroll easily against each other", where the real granules'
# "slightly elliptical cross-section ... inhibits the tendency to roll". The study compares drive power,
# specific drive power and the rolling share of the dissipation of the two shapes.
# Materials: the seed table's PA6-like set (rho 1150, G 600 MPa, nu 0.43, COR 0.65/0.75, internal COF 0.5,
# barrel 0.4 and screw 0.1 at the ends of the external range, rolling 0.01), as cases/quickstart.yaml.
# What is reduced (against the seed's 90 mm opening, 6 D after it, 36-164 bar): a 20 mm hopper opening and
# 1 D of screw after it (the machine of tests/data/cases/tiny_screw_pellets.yaml), a 10 mm outlet zone, and a
# back pressure of 0.03 bar. What was tried (round pellets unless said, one core each):
#   - 60 mm opening, 30 mm after, 15 mm zone, 5 bar, zone_full_solid_fraction 0.35: nothing left in 1 s
#     (ramp 50 ms), nor in 1.2 s with a 0.4 s pressure ramp, nor with zone_release_speed 0.05 m/s (0.8 s):
#     the channel after the opening stays at solid fraction 0.24 and the zone (2-10 pellets, 5-30 % of the
#     set force) pushes the arriving pellets back (our reading of the time series: they return along the
#     channel towards the opening); no plug forms;
#   - this machine at 0.1 bar: nothing left by 0.85 s (the zone held 5-17 pellets, about 23 fill it, and
#     applied 13-75 % of the set force), then a pinch stopped the run (guard 0.3);
#   - this machine at 0.01 bar: conveys from 0.22 s, 27.7 kg/h, stationary, zone full (0.99 of the set);
#   - this machine at 0.03 bar: round pellets begin to leave at 0.6-0.8 s (not stationary in 0.4-1 s),
#     the zone applies 0.91 of the set force; hence measure_after 1.2 s and duration 2.4 s here;
#   - elliptical pellets at 0.03 bar stopped at 0.27 s with the overlap guard at 0.3 and 0.45 (a pellet pinched
#     between the flight and the downstream edge of the hopper opening): max_overlap_fraction 0.8 for both.
# Measured here (validation/report/pellet_shape.md): both convey at 0.03 bar with the zone full (0.98-0.99 of the
# set force), stationary throughput 11-14 kg/h over the window 1.2-2.4 s; the elliptical pellets are squeezed
# between the flight and the opening's downstream edge (overlaps to 0.57 of the radius), round ones not.
# Cost: 2.4 s simulated, run by run.py in 4 stages (the quarters of the window, continued from the checkpoint):
# round 2.4 min, elliptical 8.3 min on one core (measured) (10 spheres per pellet against 2, and a time step of
# 1.30e-6 s against 1.77e-6 s, set by the smallest sphere: about 200 s of CPU per simulated second).
case:
  name: pellet_shape_elliptical

materials:
  PA6:
    density: 1150 kg/m^3          # seed table
    shear_modulus: 600 MPa        # seed table (the real modulus)
    poisson_ratio: 0.43           # seed table
    yield_strength: 70 MPa
    yield_strength_source: "PA6 tensile yield strength, dry, 70-80 MPa (typical datasheet range); the seed paper gives none"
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

gravity: 9.81 m/s^2

granules:
  material: PA6
  shape: elliptical_cylinder      # slightly elliptical section: layers of 5 spheres (envelope within 2 % of b)
  aspect_ratio: 1.25              # a/b
  diameter: 3.7133 mm             # minor axis 2b = 4 mm / 1.25^(1/3): the round pellet's volume (pi a b L = pi d^2 L / 4)
  length_ratio: 1                 # L = 2b (L/D on the minor axis, as the case reference defines it)
  diameter_sd: 2.5 %
  diameter_limit: 5 %

screw:
  diameter: 30 mm
  channel_depth: 5.5 mm           # h/D = 0.18
  lead: 30 mm                     # square pitch
  flight_width: 3 mm
  flight_clearance: 0.1 mm
  flight_edge_radius: 0.3 mm
  root_fillet_radius: 1 mm
  speed: 300 rpm
  material: screw_steel

barrel:
  material: barrel_steel
  hopper_opening_length: 20 mm    # reduced (seed: 90 mm)
  hopper_opening_angle: 90 deg
  length_after_hopper: 30 mm      # 1 D (seed: 6 D)

hopper:
  material: barrel_steel
  height: 10 mm
  fill_level: 8 mm

outlet:
  back_pressure: 0.03 bar         # see the header: 0.1 bar and 5 bar did not convey
  zone_length: 10 mm

feed_run:
  duration: 2.4 s
  measure_after: 1.2 s            # round pellets began to leave at 0.6-0.8 s at 0.03 bar
  initial_fill: channel

numerics:
  dem:
    max_overlap_fraction: 0.8     # as cases/doe_small.yaml: transient pinches at the flight and the hopper edge
  feed:
    pressure_ramp_time: 50 ms
    zone_full_solid_fraction: 0.3 # pellets of 4 mm in a 5.5 mm channel pack loosely (segments: 0.3-0.4)
    sample_interval: 1 ms

output:
  frame_interval: 100 ms
  timeseries_interval: 1 ms
