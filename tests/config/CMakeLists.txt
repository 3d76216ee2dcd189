gt_add_test(NAME test_config SOURCES test_config.cpp LIBS granutherm_config LABELS unit config)
# The command line itself: exit codes and messages of the user's contract (docs/design.md#user-contract).
gt_add_test(NAME test_cli SOURCES test_cli.cpp LIBS granutherm_common LABELS unit config)
add_dependencies(test_cli granutherm)
# Every converted value of every shipped case, bitwise as tests/data/units_reference.txt (the unit parser).
gt_add_test(NAME test_units_reference SOURCES test_units_reference.cpp LIBS granutherm_doe granutherm_config
            LABELS unit config)
# Generated bad input: every key of the case, plan and measured schemas, bad values and documented bounds.
gt_add_test(NAME test_bad_input SOURCES test_bad_input.cpp LIBS granutherm_doe granutherm_config LABELS unit config)
