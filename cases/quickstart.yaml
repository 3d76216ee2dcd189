# granutherm quickstart — the default case: a reduced 30 mm test stand of the seed study.
#
# What it is: the seed study's 30 mm feed section (cases/test_stand_30mm.yaml) with the real bore, channel
# depth h = 5.5 mm, square pitch t = D = 30 mm and the real shear modulus G = 600 MPa (Pi_N in the seed's
# range), flood-fed with PA6-like spheres through a hopper opening, conveying against 36 bar (the low end of
# the seed's 36-164 bar window) applied as the test stand applies it: by the force-controlled plate beyond
# the flight (docs/feed-section.md#which-outlet). It runs until its answers are stationary
# (docs/feed-section.md#run-until-stationary: the hold-up balances, no trend over whole revolutions, standard
# errors of throughput and drive power at most 3 %) and says in words if it reaches its 4 s limit first.
# What is reduced, and why (so that it answers in a few minutes):
#   - granule size: 4 mm spheres (the seed's largest; 3 mm in the full test stand): fewer granules;
#   - screw length: a 60 mm hopper opening (seed: 90 mm) and 2 D of screw after it (seed: 6 D);
#   - screw speed 600 rpm (seed 150-640 rpm): revolutions of 0.1 s, so that the 8-13 revolutions a 3 %
#     standard error needs take about 1 s of simulated time (twice that at 300 rpm).
# Why it conveys: barrel friction 0.4 against a screw at 0.1 (the ends of the seed's external range):
# block-flow theory says this smooth bore can build 36 bar over 2 D (`granutherm check` prints the stall
# check); with equal frictions it stalls (docs/blockflow.md).
# Two choices as on the full stand (cases/test_stand_30mm.yaml's header): a 2 mm chamber between flight end
# and plate (one granule radius; the drive power grows with the chamber's length: validation/report/
# plate_chamber.md) and the hysteretic law's loading stiffness of a fully plastic contact (K1 = 6 pi R* Y,
# `contact.hysteretic_loading: tabor`; EDEM's 5 R* Y crushed granules at 164 bar).
# What to expect (measured 2026-12-22 on one loaded core: 2 min 45 s; 1.9 s simulated, 810 granules): the
# window opens at 1.1 s, steady over the 4 revolutions before it, and the run stops at 1.9 s, stationary over
# 8 revolutions; throughput 70.4 +- 1.8 kg/h, torque 8.85 +- 0.25 N m, drive power 556 +- 16 W, specific
# drive power 28.4 +- 1.1 J/g (standard errors of the window means); the plate holds 36.02 bar at 4.0 mm mean
# opening; 99 % of the window's outflow was fed by the hopper (mean residence 1.1 s); the energy ledger closes
# to about 6e-5 of the drive work; 0.1 % of the dissipation is in contacts overlapping beyond 30 % of the
# radius (at most 45 %). Heat (bridged to the steady state after about 5 min of operation): granules leave at
# about 31.5 degC (fed at 20), the barrel takes 175 W through the bore (the pairs of thermocouples imply
# 163 W: `granutherm thermocouples`), thermocouples read 22-40 degC, the bath of 36 s in 5 L rises by about
# 0.6 K, and the enthalpy balance closes to 0.5 % of the drive power.
# The seed's EDEM force field instead of the plate: `--set outlet.back_pressure_by=zone` (the zone keys below;
# it applies only the part of the set pressure its fill carries: about 55 % on this machine at 300 rpm with
# EDEM's stiffness, where it conveyed 13.4 kg/h against the plate's 42.5 kg/h; docs/feed-section.md#which-outlet).
case:
  name: quickstart
  description: >-
    Reduced seed-study 30 mm test stand: 60 mm hopper opening, 2 D of screw, 4 mm PA6-like spheres, 36 bar.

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
  hysteretic_loading: tabor       # K1 = 6 pi R* Y, a fully plastic contact, as the full stand (cases/test_stand_30mm.yaml's header)

gravity: 9.81 m/s^2

granules:
  material: PA6
  shape: sphere
  diameter: 4 mm                  # seed range 2-4 mm
  diameter_sd: 2.5 %
  diameter_limit: 5 %             # the seed's distribution limits

screw:
  diameter: 30 mm
  channel_depth: 5.5 mm           # h/D = 0.18 (seed 0.15-0.2)
  lead: 30 mm                     # square pitch
  flight_width: 3 mm
  flight_clearance: 0.1 mm        # below the smallest granule radius (docs/physics/screw-geometry-and-block-flow.md#geometry)
  flight_edge_radius: 0.3 mm
  root_fillet_radius: 1 mm
  speed: 600 rpm                  # seed 150-640 rpm for D = 30 mm (why 600: the header)
  material: screw_steel

barrel:
  material: barrel_steel
  hopper_opening_length: 60 mm    # reduced (seed: 90 mm)
  hopper_opening_angle: 90 deg
  length_after_hopper: 60 mm      # 2 D (seed: 6 D)
  hopper_edge_radius: 0 mm        # sharp: the seed's EDEM geometry; a machined edge is broken 0.5-1 mm (validation/report/hopper_edge.md)

hopper:
  material: barrel_steel
  height: 20 mm
  fill_level: 16 mm

outlet:
  back_pressure: 36 bar
  back_pressure_by: plate         # the stand's spring-loaded cone: a force-controlled plate beyond the flight; `zone`: the seed's EDEM force field (docs/feed-section.md#which-outlet)
  plate:
    chamber_length: 2 mm          # flight end to the plate's seat: one granule radius, as the full stand (validation/report/plate_chamber.md)
    max_speed: 0.5 m/s            # the servo's speed limit
    max_opening: 8 mm             # the cone's stroke (here the plate opens 4.0 mm on average, at most 4.8 mm)
  zone_length: 20 mm              # back_pressure_by: zone
  zone_force: limited             # grows with the zone's fill; `full` throws a loose zone's granules back (docs/feed-section.md)

feed_run:
  until: stationary               # the window opens once 4 revolutions are steady, the run stops once it is steady and precise
  duration: 4 s                   # the limit: 40 revolutions
  measure_after: 0.4 s            # the earliest window start (the plate's force has risen, the channel filled)
  initial_fill: compacted         # a lattice near the running channel's density: a shorter fill transient

block_flow:
  bulk_density: 620 kg/m^3        # poured PA6 granules
  stress_ratio: 1
  intake_pressure: 1 bar

heat:
  # Heat (docs/coupled-heat.md): friction heat of every contact into the granules and the barrel, contact
  # conduction, the barrel's finite-volume model cooled by water bores; then the bridge to the steady state
  # the test stand reaches after minutes (the DEM run covers 1.5 s of it).
  initial_temperature: 20 degC    # granules, barrel and screw at the start
  feed_temperature: 20 degC
  mode: bridged
  barrel:
    outer_diameter: 90 mm         # feed bush of a 30 mm extruder (assumed; the seed paper gives none)
    cooling:
      kind: bores
      pitch_diameter: 66 mm
      count: 8
      bore_diameter: 8 mm
      heat_transfer_coefficient: 3000 W/(m^2 K)   # docs/physics/materials.md#cooling-channel: water, turbulent, 6-8 mm bores
      coolant_temperature: 20 degC
    outer_heat_transfer_coefficient: 10 W/(m^2 K)
    ambient_temperature: 20 degC
  screw: adiabatic                # not cooled; no net exchange in steady operation (docs/coupled-heat.md)
  thermocouples:                  # three axial positions, two depths each (the seed's test stand)
    - {name: TC1_2mm, z: 70 mm, depth: 2 mm}
    - {name: TC1_10mm, z: 70 mm, depth: 10 mm}
    - {name: TC2_2mm, z: 90 mm, depth: 2 mm}
    - {name: TC2_10mm, z: 90 mm, depth: 10 mm}
    - {name: TC3_2mm, z: 110 mm, depth: 2 mm}
    - {name: TC3_10mm, z: 110 mm, depth: 10 mm}
  water_bath:                     # the seed's: 36 s of granules into 5 L of water
    collect_time: 36 s
    water_volume: 5 L
    water_temperature: 20 degC
    vessel_heat_capacity: 470 J/K # 1 kg steel bucket (docs/physics/water-bath-and-balance.md#mixing-calorimetry); the seed's glass basin is not specified

numerics:
  coupling_interval: 1 ms         # heat windows (granule thermal time constants are minutes)
  dem:
    time_step_fraction: 0.2
    # Overlaps beyond pinch_overlap_fraction (default 0.3) of the radius are beyond the law's small-strain
    # basis: such contact-steps are counted and reported in summary.json (feed_section.pinches); only
    # max_overlap_fraction (default 1, the centre on the surface) stops a run. Here they are rare (0.1 % of
    # the dissipation); with EDEM's softer K1 = 5 R* Y and an 8 mm chamber they held 8 % of it.
  feed:
    zone_full_solid_fraction: 0.42  # back_pressure_by: zone; 4 mm spheres in a 5.5 mm channel pack far below the bulk value

output:
  frame_interval: 20 ms
  timeseries_interval: 1 ms
