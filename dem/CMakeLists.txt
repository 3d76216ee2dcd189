# SPDX-License-Identifier: MIT
# granutherm_dem: particles, contact laws, neighbor search, walls, integrator, energy ledger (no thermal/IO).
add_library(granutherm_dem src/material.cpp src/system.cpp src/system_neighbors.cpp src/system_forces.cpp src/system_pairs.cpp src/system_checkpoint.cpp src/system_guards.cpp src/packing.cpp src/rigid_body.cpp
                          src/clump.cpp)
target_include_directories(granutherm_dem PUBLIC include PRIVATE src)
# sqrt without the errno branch (we never read errno); IEEE results unchanged
target_compile_options(granutherm_dem PRIVATE -fno-math-errno)
# the pair pass's vector kernel (SSE2 and AVX2 builds): no contraction to FMA, so that both give the bits of
# the plain IEEE operations; no FP traps assumed (nothing enables them), so that GCC may compute both sides
# of a select (if-conversion) - the values are unchanged. GT_VEC_REPORT=ON prints GCC's vectorisation
# report of that file.
set_source_files_properties(src/system_pairs.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=off;-fno-trapping-math")
option(GT_VEC_REPORT "GCC vectorisation report of dem/src/system_pairs.cpp" OFF)
if(GT_VEC_REPORT)
  set_property(SOURCE src/system_pairs.cpp APPEND PROPERTY COMPILE_OPTIONS "-fopt-info-vec-optimized"
                                                                           "-fopt-info-vec-missed")
endif()
target_link_libraries(granutherm_dem PUBLIC granutherm_common Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE granutherm_warnings)

