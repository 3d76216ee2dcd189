# granutherm — the seed study's 30 mm test stand (feed section), full size.
#
# What it is: the extended feed section of a 30 mm single-screw extruder (seed paper, "validation"): screw
# D = 30 mm, channel depth h = 5.5 mm (h/D = 0.18), square pitch t = D, a 90 mm hopper opening and 6 D of
# screw after it, flood-fed with 3 mm spherical PA6-like granules (seed material table), against a back
# pressure at the outlet: the stand's spring-loaded cone, here the force-controlled plate 1.5 mm (one granule
# radius) beyond the flight's end (the seed's EDEM force field is `back_pressure_by: zone`, kept for comparing
# with the seed).
# Two choices made for the seed's pressures (issue 19; validation/report/plate_chamber.md):
#   - the chamber between flight end and plate as short as the granules allow: the plug in it is sheared
#     between the turning root and the barrel at the full back pressure, so the drive power grows with its
#     length (reduced stand, 36 bar: 767, 847, 1010, 1175 W at 2, 4, 6, 8 mm, the throughput unchanged; 16 mm
#     crushed granules at the flight's end), while the stand's cone sits at the screw's end ("between the
#     cone and the barrel flange the conveyed granules pass through the discharge gap", seed paper);
#   - the hysteretic law's loading stiffness of a fully plastic contact, K1 = 6 pi R* Y (Tabor's mean
#     pressure 3 Y; `contact.hysteretic_loading: tabor`), not EDEM's 5 R* Y, which with the real yield
#     strength carries only 0.8 Y and crushed granules at 164 bar (overlap 100 % of the radius at 0.21 s on
#     the reduced stand; with tabor it conveys 55 kg/h there). The heat model's contact radius uses the same
#     3 Y (docs/physics/contact-laws.md#loading-stiffness).
# Operating window of the seed study for this screw: 150-640 rpm (Pi_N 1.04e-4 ... 4.43e-4), back pressure
# 36-164 bar, external friction 0.1-0.4, granules 2-4 mm (L/D 1-2 for cylinders).
# Why it conveys: a smooth bore with barrel friction 0.4 against a screw at 0.1 builds the pressure by
# block-flow theory (`granutherm check` prints the stall check: it can build 36 bar over 6 D); with equal
# frictions it stalls (docs/blockflow.md). Open (issue 19): a configuration in which every corner of the
# seed's window conveys. Measured at 164 bar on the reduced stand (validation/report/seed_corners.md): with
# equal frictions the smooth bore stalls at F = 0.1 but conveys at F = 0.4 (39 kg/h, where block flow says
# it stalls); 4 axial grooves (5 x 4.5 mm) make F = 0.1 convey (about 100 kg/h) but crushed granules at
# F = 0.4, and the hopper's front wall has no opening for a groove under the window yet (energy created
# there), so no grooves are chosen here.
# How it runs: from a compacted channel fill (a lattice, 1.8 times the loose fill's granules), the window
# opens once 4 revolutions are steady and the run stops once the window is steady with standard errors
# below 3 % (docs/feed-section.md#run-until-stationary), at the latest at 12 s. Another operating point of
# the same machine starts from a finished run's state: `granutherm run CASE --start-from RUN/checkpoint.bin`
# (docs/restart.md#warm-start).
# Cost: about 6900 granules once full, time step 1.3e-6 s, so one screw revolution at 150 rpm is 3e5 steps,
# about 2e9 particle-steps: measured (8 mm chamber, EDEM's stiffness, one core beside other work) 1.9 s of
# simulated time per hour of wall time, i.e. about 13 minutes per revolution at 150 rpm. The time to a
# stationary answer is measured in validation/test_stand/ (issue 19).
case:
  name: test_stand_30mm
  description: >-
    Seed-study 30 mm test stand: 90 mm hopper opening, 6 D of screw, PA6-like spheres, 36 bar.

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
  hysteretic_loading: tabor       # K1 = 6 pi R* Y, a fully plastic contact (header; EDEM's 5 R* Y crushes granules at 164 bar)

numerics:
  coupling_interval: 1 ms         # heat windows
  dem:
    time_step_fraction: 0.2       # of the Rayleigh time of the smallest sphere (seed: 20 %)

gravity: 9.81 m/s^2

granules:
  material: PA6
  shape: sphere
  diameter: 3 mm                  # seed range 2-4 mm
  diameter_sd: 2.5 %
  diameter_limit: 5 %             # the seed's distribution limits

screw:
  diameter: 30 mm
  channel_depth: 5.5 mm           # h/D = 0.18 (seed 0.15-0.2)
  lead: 30 mm                     # square pitch
  flight_width: 3 mm              # e ~ 0.1 D
  flight_clearance: 0.1 mm        # below the smallest granule radius (docs/physics/screw-geometry-and-block-flow.md#geometry)
  flight_edge_radius: 0.3 mm
  root_fillet_radius: 1 mm
  speed: 150 rpm                  # seed 150-640 rpm for D = 30 mm
  material: screw_steel

barrel:
  material: barrel_steel
  hopper_opening_length: 90 mm    # the seed test stand's optimized opening
  hopper_opening_angle: 90 deg
  length_after_hopper: 180 mm     # 6 D
  hopper_edge_radius: 0 mm        # sharp: the seed's EDEM geometry; a machined edge is broken 0.5-1 mm (validation/report/hopper_edge.md)

hopper:
  material: barrel_steel
  height: 40 mm
  fill_level: 30 mm

outlet:
  back_pressure: 36 bar           # seed 36-164 bar
  back_pressure_by: plate         # the stand's spring-loaded cone: a force-controlled plate beyond the flight; `zone`: the seed's EDEM force field, for comparing with the seed (docs/feed-section.md#which-outlet)
  plate:
    chamber_length: 1.5 mm        # flight end to the plate's seat: one granule radius (header; validation/report/plate_chamber.md)
    max_speed: 0.5 m/s            # the servo's speed limit (docs/feed-section.md): fast against the opening the throughput needs
    max_opening: 8 mm             # the cone's stroke: with 4 mm the plate sat on its stop from 1.6 s on (opening 3.94 mm mean, 1772 N against the set 1525 N)
  zone_length: 30 mm              # one lead (back_pressure_by: zone)
  zone_force: limited            # grows with the zone's fill; `full` throws a loose zone's granules back (docs/feed-section.md)

feed_run:
  until: stationary               # the window opens once 4 revolutions are steady, the run stops once it is steady and precise
  duration: 12 s                  # the limit: 30 revolutions at 150 rpm
  measure_after: 0.8 s            # the earliest window start (the back pressure has risen, the channel filled)
  initial_fill: compacted         # a lattice near the running channel's density: a shorter fill transient

heat:
  # The test stand's heat answers (docs/coupled-heat.md): thermocouples at three axial positions, two depths
  # each (seed paper: type J, "three axial positions in two different depths"), water-cooled bores, the
  # water bath of 36 s into 5 L; the bridge carries the DEM window to the thermal steady state.
  initial_temperature: 20 degC
  feed_temperature: 20 degC
  mode: bridged
  barrel:
    outer_diameter: 90 mm         # assumed feed bush (the seed paper gives no drawing)
    cooling:
      kind: bores
      pitch_diameter: 66 mm
      count: 8
      bore_diameter: 8 mm
      heat_transfer_coefficient: 3000 W/(m^2 K)   # docs/physics/materials.md#cooling-channel
      coolant_temperature: 20 degC
    outer_heat_transfer_coefficient: 10 W/(m^2 K)
    ambient_temperature: 20 degC
  screw: adiabatic
  thermocouples:                  # after the opening (90 mm): at 1.5 D, 3.5 D and 5.5 D
    - {name: TC1_2mm, z: 135 mm, depth: 2 mm}
    - {name: TC1_10mm, z: 135 mm, depth: 10 mm}
    - {name: TC2_2mm, z: 195 mm, depth: 2 mm}
    - {name: TC2_10mm, z: 195 mm, depth: 10 mm}
    - {name: TC3_2mm, z: 255 mm, depth: 2 mm}
    - {name: TC3_10mm, z: 255 mm, depth: 10 mm}
  water_bath:
    collect_time: 36 s
    water_volume: 5 L
    water_temperature: 20 degC
    vessel_heat_capacity: 470 J/K # 1 kg steel bucket (docs/physics/water-bath-and-balance.md#mixing-calorimetry); the seed's glass basin is not specified

block_flow:
  bulk_density: 620 kg/m^3        # poured PA6 granules
  stress_ratio: 1
  intake_pressure: 1 bar

output:
  frame_interval: 50 ms
  timeseries_interval: 1 ms
