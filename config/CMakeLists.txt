# SPDX-License-Identifier: MIT
# Case files: schema, YAML reading with validation, SI conversion (granutherm_config).
add_library(granutherm_config src/schema.cpp src/case_reader.cpp src/case_schema.cpp src/feed_schema.cpp src/heat_schema.cpp src/measured_schema.cpp src/feed_fit.cpp src/restart_keys.cpp)
target_include_directories(granutherm_config PUBLIC include)
# granutherm_dem: the pellet templates, for the feed section's clearance and fit checks (feed_fit.cpp);
# granutherm_screw_geometry: the analytic screw those checks build (its types are in feed_fit.hpp)
target_link_libraries(granutherm_config PUBLIC granutherm_common granutherm_screw_geometry fmt::fmt
                      PRIVATE yaml-cpp granutherm_dem granutherm_warnings)
