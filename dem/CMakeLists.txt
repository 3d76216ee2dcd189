# SPDX-License-Identifier: MIT
# granutherm_dem: particles, contact laws, neighbor search, walls, integrator, energy ledger (no thermal/IO).
add_library(granutherm_dem src/material.cpp src/system.cpp src/system_neighbors.cpp src/system_forces.cpp src/system_checkpoint.cpp src/system_guards.cpp src/packing.cpp src/rigid_body.cpp
                          src/clump.cpp)
target_include_directories(granutherm_dem PUBLIC include PRIVATE src)
# sqrt without the errno branch (we never read errno); IEEE results unchanged
target_compile_options(granutherm_dem PRIVATE -fno-math-errno)
target_link_libraries(granutherm_dem PUBLIC granutherm_common Eigen3::Eigen OpenMP::OpenMP_CXX
                      PRIVATE granutherm_warnings)

