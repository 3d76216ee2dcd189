# The DoE warm-start test: the tiny screw at two speeds and two centre replicates; the points after the first
# start from the nearest finished point (docs/doe.md#warm-starts), the second centre replicate afresh.
plan:
  name: tiny_screw_warm
  description: drive power of the tiny screw against its speed, warm-started
  base_case: ../cases/tiny_screw.yaml
  warm_start: true
  set: ["feed_run.duration=0.08 s", "feed_run.measure_after=0.04 s", "output.frame_interval=40 ms"]
design:
  kind: full_factorial
  levels: 2
  center_points: 2
factors:
  - name: screw speed
    symbol: N
    key: screw.speed
    low: 200
    high: 400
    unit: rpm
fit:
  primary: drive_power_W
  model: linear
