gt_add_test(NAME test_units SOURCES test_units.cpp LIBS granutherm_common LABELS unit config)
gt_add_test(NAME test_progress SOURCES test_progress.cpp LIBS granutherm_common LABELS unit)
