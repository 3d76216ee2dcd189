# granutherm doe_small — the seed study's design of experiments at reduced resolution.
#
# What it is: a face-centred central composite design over three of the seed's seven factors, screw speed
# (A, as Pi_N = N D sqrt(rho/G)), back pressure (E) and the screw's external friction (F), on the reduced
# 30 mm test stand (cases/quickstart.yaml). 8 cube + 6 axial points = 14 points; the quadratic model has 10
# terms, so 4 residual degrees of freedom (a centre point would add a 5th and cost a run).
# What is reduced: the number of factors (3 of 7), the resolution of each run (the quickstart's), and the
# particle frames written (one per 20 ms: the fits need summary.json only).
# F varies the granule-screw friction only, below the granule-barrel friction of the base case: a smooth
# bore with barrel friction close to the screw's cannot build 36-164 bar
# (docs/physics/screw-geometry-and-block-flow.md#flat-plate, docs/design.md#screw-and-barrel);
# cases/doe_seed.yaml varies both, as the seed study did.
#
# Run (2 cores): granutherm doe cases/doe_small.yaml -o doe-small --run -J 2 -j 1 --fit --plot
# Measured (2026-12-13, 2 shared cores, --run -J 2 -j 1; validation/report/doe_small/README.md): all 14 points
# finish with the overlap guard at 80 % (below); 16 runs summed to 88 min of wall time on a busy machine (about
# 25 min at J = 2 on 2 quiet cores, estimated). Drive power: R^2 0.974, adjusted 0.915, predicted 0.690, 4 residual
# dof; throughput: R^2 0.986. The 150 rpm / 164 bar corner conveys nothing, so its specific drive power and outlet
# temperature are undefined (left out of those fits: 2 residual dof, poor fits near the stall). The primary
# response is therefore the drive power, as in the seed's Figure 3.
plan:
  name: doe_small
  description: >-
    Specific drive power of the reduced 30 mm test stand against screw speed, back pressure and screw
    friction (face-centred CCD, 14 points, quadratic model with 4 residual degrees of freedom).
  base_case: quickstart.yaml
  # at 100-164 bar and 395-640 rpm granules pinched between the flight and the hopper window's downstream
  # edge pass 45 % of the radius for a moment and then escape (the quickstart at 100 bar / screw friction 0.2,
  # ledger closed to 2e-6); the DEM cannot cut a granule as the real edge does (docs/feed-section.md, Limits).
  # Such pinches are counted per point (summary.json feed_section.pinches), they no longer stop a run.
  # the quickstart as it was when this plan was measured (2026-12-13): the outlet zone, 1.5 s from a filled
  # channel, measured after 0.9 s, EDEM's loading stiffness; the quickstart has since moved to the plate,
  # runs until stationary with the plastic loading stiffness (issue 19), and the plan on the full stand with
  # the plate is issue 20's
  set: ["output.frame_interval=20 ms", "outlet.back_pressure_by=zone", "feed_run.until=duration",
        "feed_run.duration=1.5 s", "feed_run.measure_after=0.9 s", "feed_run.initial_fill=channel",
        "contact.hysteretic_loading=edem"]

design:
  kind: central_composite       # alpha = 1: face-centred, every point inside the ranges
  axial_distance: 1
  center_points: 0

factors:
  - factor: screw_speed         # A: Pi_N 1.04e-4 ... 4.43e-4 = 150 ... 640 rpm at D = 30 mm (seed range)
  - factor: back_pressure       # E: 36 ... 164 bar (seed range)
  - factor: external_friction   # F: granule-screw friction only (see above)
    walls: [screw]
    low: 0.1
    high: 0.3

fit:
  primary: drive_power_W
  responses: [specific_drive_power_J_per_g, throughput_kg_per_h, granule_outlet_T_mean_degC]
  model: quadratic
