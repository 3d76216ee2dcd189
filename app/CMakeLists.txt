# SPDX-License-Identifier: MIT
# The `granutherm` command line (CLI11): one file per verb.
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/generated/granutherm/app/version_info.hpp @ONLY)
add_executable(granutherm main.cpp version.cpp run_case.cpp cmd_check.cpp check_other_files.cpp cmd_schema.cpp cmd_run.cpp cmd_bench.cpp cmd_bath.cpp bath_design.cpp cmd_thermocouples.cpp cmd_balance.cpp cmd_doe.cpp)
target_include_directories(granutherm PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_link_libraries(granutherm PRIVATE granutherm_feed granutherm_shear_bed granutherm_doe granutherm_bench granutherm_config CLI11::CLI11 fmt::fmt OpenMP::OpenMP_CXX
                      Eigen3::Eigen hdf5::hdf5 SUNDIALS::cvodes granutherm_warnings)
# `granutherm doe --plot` runs post/plot_doe.py of this source tree.
target_compile_definitions(granutherm PRIVATE GT_POST_DIR="${CMAKE_SOURCE_DIR}/post" GT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
