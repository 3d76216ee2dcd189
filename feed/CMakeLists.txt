# SPDX-License-Identifier: MIT
# feed/: the extruder's feed section as a scenario (docs/feed-section.md): the screw-and-barrel set-up from
# the case, hopper insertion, the outlet (body-force zone or pressure plate), segments, answers, its
# checkpoint and the run loop; and the block-flow (solid-plug) baseline beside it (blockflow/).
add_subdirectory(blockflow)
add_subdirectory(geometry)
add_library(granutherm_feed src/screw_walls.cpp src/outlet_zone.cpp src/barrel_mesh.cpp src/from_case.cpp src/run.cpp src/run_loop.cpp src/stationarity.cpp src/stationarity_json.cpp src/checkpoint.cpp src/insertion.cpp src/segments.cpp
                            src/answers.cpp)
target_include_directories(granutherm_feed PUBLIC include)
target_link_libraries(granutherm_feed PUBLIC granutherm_coupling granutherm_blockflow granutherm_screw_geometry
                      granutherm_config granutherm_io granutherm_dem granutherm_thermal granutherm_common fmt::fmt
                      OpenMP::OpenMP_CXX PRIVATE granutherm_warnings)
