# SPDX-License-Identifier: MIT
# Feed section: analytic screw/barrel geometry and the block-flow baseline (labels unit + feed).
gt_add_test(NAME test_blockflow SOURCES test_blockflow.cpp LIBS granutherm_blockflow LABELS unit feed)
gt_add_test(NAME test_screw_geometry SOURCES test_screw_geometry.cpp test_barrel_geometry.cpp test_screw_flight_end.cpp test_hopper_fillet.cpp LIBS granutherm_screw_geometry LABELS unit feed)
gt_add_test(NAME test_outlet_flange SOURCES test_outlet_flange.cpp LIBS granutherm_screw_geometry LABELS unit feed)
gt_add_test(NAME test_stationarity SOURCES test_stationarity.cpp LIBS granutherm_feed LABELS unit feed)
gt_add_test(NAME test_screw_wall SOURCES test_screw_wall.cpp LIBS granutherm_feed LABELS unit feed)
# The feed-section run through the binary.
gt_add_test(NAME test_feed_run SOURCES test_feed_run.cpp LIBS granutherm_io granutherm_common LABELS unit feed)
add_dependencies(test_feed_run granutherm)
# Checkpoint/restart of the granular dynamics (issue 5): bitwise continuation, bad checkpoints; files.
gt_add_test(NAME test_dem_checkpoint SOURCES test_checkpoint.cpp LIBS granutherm_feed LABELS unit feed)
gt_add_test(NAME test_dem_checkpoint_file SOURCES test_checkpoint_file.cpp LIBS granutherm_coupling LABELS unit feed)
# Checkpoint/restart of the feed-section run through the binary (docs/restart.md).
gt_add_test(NAME test_feed_restart SOURCES test_feed_restart.cpp LIBS granutherm_io granutherm_common LABELS unit feed)
add_dependencies(test_feed_restart granutherm)
# feed_run.until: stationary through the binary: stops when steady and precise, says so at its limit, restarts.
gt_add_test(NAME test_feed_until_stationary SOURCES test_feed_until_stationary.cpp LIBS granutherm_io granutherm_common LABELS unit feed)
add_dependencies(test_feed_until_stationary granutherm)
# feed_run.initial_fill: compacted (the staggered lattice) through the binary.
gt_add_test(NAME test_compacted_fill SOURCES test_compacted_fill.cpp LIBS granutherm_io granutherm_common LABELS unit feed)
add_dependencies(test_compacted_fill granutherm)
# --start-from: the warm start at another operating point through the binary.
gt_add_test(NAME test_feed_warm_start SOURCES test_feed_warm_start.cpp LIBS granutherm_io granutherm_common LABELS unit feed)
add_dependencies(test_feed_warm_start granutherm)
# `granutherm bench b3 --start RUN`: the test stand's benchmark from a run's checkpoint, through the binary.
gt_add_test(NAME test_bench_b3 SOURCES test_bench_b3.cpp LABELS unit feed)
add_dependencies(test_bench_b3 granutherm)
# barrel.hopper_edge_radius through the binary: its range and refusals (exit 2 naming the key).
gt_add_test(NAME test_hopper_edge_key SOURCES test_hopper_edge_key.cpp LABELS unit feed)
add_dependencies(test_hopper_edge_key granutherm)
