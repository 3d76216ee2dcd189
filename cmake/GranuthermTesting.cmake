# SPDX-License-Identifier: MIT
# gt_add_test(NAME <exe> SOURCES <files...> LIBS <targets...> LABELS <labels...>)
# One GoogleTest executable; every TEST() in it becomes a ctest test carrying LABELS
# (always `unit` or `regression`, plus the module label: dem multisphere feed thermal coupling doe io config).
include(GoogleTest)
function(gt_add_test)
  cmake_parse_arguments(T "" "NAME" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${T_NAME} ${T_SOURCES})
  target_include_directories(${T_NAME} PRIVATE ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main granutherm_warnings)
  target_compile_definitions(${T_NAME} PRIVATE GT_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                               GT_BINARY_DIR="${CMAKE_BINARY_DIR}")
  gtest_discover_tests(${T_NAME} DISCOVERY_TIMEOUT 60)
  # Labels: gtest_discover_tests(PROPERTIES LABELS "unit;io") flattens the list (LABELS=unit plus a stray
  # "io"), so apply them after discovery, to the test list the discovery script sets (<exe>_TESTS).
  set(labels_file "${CMAKE_CURRENT_BINARY_DIR}/${T_NAME}_labels.cmake")
  # Environment: one OpenMP thread per test unless a test asks for more (ctest runs nproc tests at once),
  # passive waiting, so that a test that does ask for more threads does not spin against the other jobs
  # for the same cores (the force pass has barriers every step; spinning on a shared core costs a time
  # slice each), and fixed thread counts (GT_FIXED_THREADS: a test of 2 threads runs 2, never the
  # one-thread fall-back of dem/thread_choice.hpp, which tests/dem tests on its own).
  file(WRITE "${labels_file}"
       "foreach(t IN LISTS ${T_NAME}_TESTS)\n  set_tests_properties(\"\${t}\" PROPERTIES LABELS \"${T_LABELS}\" "
       "ENVIRONMENT \"OMP_NUM_THREADS=1;OMP_WAIT_POLICY=passive;GT_FIXED_THREADS=1\")\nendforeach()\n")
  set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES "${labels_file}")
endfunction()
