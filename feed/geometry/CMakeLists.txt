# SPDX-License-Identifier: MIT
# Analytic screw and barrel geometry (granutherm_screw_geometry): exact distance functions in the rotating
# screw frame, for the DEM wall contacts (docs/design.md#screw-and-barrel,
# docs/physics/screw-geometry-and-block-flow.md#screw-and-dem-set-up, docs/screw-geometry.md).
add_library(granutherm_screw_geometry src/screw_geometry.cpp src/barrel_geometry.cpp src/hopper_fillet.cpp
                                      src/derived.cpp)
target_include_directories(granutherm_screw_geometry PUBLIC include)
target_link_libraries(granutherm_screw_geometry PUBLIC Eigen3::Eigen granutherm_common PRIVATE granutherm_warnings)

# Micro-benchmark (not a ctest): ns per sphere query.
add_executable(bench_screw_geometry bench/bench_screw_geometry.cpp)
target_link_libraries(bench_screw_geometry PRIVATE granutherm_screw_geometry granutherm_warnings)
