# SPDX-License-Identifier: MIT
gt_add_test(NAME test_dem_contact SOURCES test_contact.cpp LIBS granutherm_dem LABELS unit dem)
gt_add_test(NAME test_dem_friction SOURCES test_friction.cpp LIBS granutherm_dem LABELS unit dem)
gt_add_test(NAME test_dem_system SOURCES test_system.cpp LIBS granutherm_dem LABELS unit dem)
gt_add_test(NAME test_dem_b1 SOURCES test_b1.cpp LIBS granutherm_bench LABELS unit dem)
gt_add_test(NAME test_dem_threads SOURCES test_threads.cpp LIBS granutherm_dem LABELS unit dem)
gt_add_test(NAME test_dem_simd SOURCES test_simd.cpp LIBS granutherm_dem LABELS unit dem)
