# SPDX-License-Identifier: MIT
# coupling/: DEM <-> heat (friction heat deposit and partition, contact conductance, the barrel and granule
# heat of a run, the bridge to the thermal steady state, water bath, enthalpy balance), and the small
# case-to-engine glue that every scenario shares (dem_from_case, dem_checkpoint, granule_frames, power_split).

# Explicit per-step contact conduction on the DEM contact slots (LIGGGHTS-style; the b1-heat benchmark):
# its own small target so the benchmarks need no config/io.
add_library(granutherm_contact_conduction src/contact_conduction.cpp)
target_include_directories(granutherm_contact_conduction PUBLIC include)
target_link_libraries(granutherm_contact_conduction PUBLIC granutherm_dem granutherm_thermal OpenMP::OpenMP_CXX
                      PRIVATE granutherm_warnings)
target_compile_options(granutherm_contact_conduction PRIVATE -fno-math-errno)  # as dem/: sqrt without errno

add_library(granutherm_coupling src/dem_from_case.cpp src/thermal_from_case.cpp src/water_bath.cpp
                                src/measured_balance.cpp src/bed_heat.cpp src/feed_heat.cpp src/feed_heat_checkpoint.cpp
                                src/heat_bridge.cpp src/feed_heat_answers.cpp src/granule_frames.cpp
                                src/dem_checkpoint.cpp src/pinch_report.cpp)
target_include_directories(granutherm_coupling PUBLIC include)
target_link_libraries(granutherm_coupling PUBLIC granutherm_contact_conduction granutherm_config granutherm_io granutherm_dem
                      granutherm_thermal granutherm_common
                      fmt::fmt OpenMP::OpenMP_CXX PRIVATE granutherm_warnings)

