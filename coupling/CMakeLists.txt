# SPDX-License-Identifier: MIT
# coupling/: the run loop across time scales (granutherm_coupling), case-file reading (config/),
# output (io/). Each part is its own target.
foreach(part io config blockflow)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

# Explicit per-step contact conduction on the DEM contact slots (LIGGGHTS-style; the b1-heat benchmark):
# its own small target so the benchmarks need no config/io.
add_library(granutherm_contact_conduction src/contact_conduction.cpp)
target_include_directories(granutherm_contact_conduction PUBLIC include)
target_link_libraries(granutherm_contact_conduction PUBLIC granutherm_dem granutherm_thermal OpenMP::OpenMP_CXX
                      PRIVATE granutherm_warnings)
target_compile_options(granutherm_contact_conduction PRIVATE -fno-math-errno)  # as dem/: sqrt without errno

add_library(granutherm_coupling src/signals.cpp src/progress.cpp src/dem_from_case.cpp src/shear_bed.cpp
                                src/run_case.cpp src/thermal_from_case.cpp
                                src/feed_from_case.cpp src/water_bath.cpp src/measured_balance.cpp src/bed_heat.cpp src/feed_heat.cpp src/feed_heat_checkpoint.cpp src/heat_bridge.cpp src/feed_heat_answers.cpp
                                src/granule_frames.cpp src/feed_run.cpp src/feed_checkpoint.cpp src/feed_insertion.cpp
                                src/feed_segments.cpp src/feed_answers.cpp src/dem_checkpoint.cpp)
target_include_directories(granutherm_coupling PUBLIC include)
target_link_libraries(granutherm_coupling PUBLIC granutherm_contact_conduction granutherm_config granutherm_io granutherm_dem granutherm_screw_geometry granutherm_blockflow
                      granutherm_thermal granutherm_common
                      fmt::fmt OpenMP::OpenMP_CXX PRIVATE granutherm_warnings)

# Design of experiments over cases (uses the block-flow baseline of the feed section).
add_subdirectory(doe)
