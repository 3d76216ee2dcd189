gt_add_test(NAME test_run SOURCES test_run.cpp LIBS granutherm_io granutherm_common LABELS unit coupling)
add_dependencies(test_run granutherm)
gt_add_test(NAME test_thermal_from_case SOURCES test_thermal_from_case.cpp LIBS granutherm_coupling LABELS unit coupling)
gt_add_test(NAME test_water_bath SOURCES test_water_bath.cpp LIBS granutherm_coupling LABELS unit coupling)
gt_add_test(NAME test_measured_balance SOURCES test_measured_balance.cpp LIBS granutherm_coupling LABELS unit coupling)
# The bath and balance verbs through the binary.
gt_add_test(NAME test_bath_cli SOURCES test_bath_cli.cpp LIBS granutherm_io granutherm_common LABELS unit coupling)
add_dependencies(test_bath_cli granutherm)
# `granutherm thermocouples`: the 3-pair estimate from the field file and the proposed placement.
gt_add_test(NAME test_thermocouple_placement SOURCES test_thermocouple_placement.cpp LIBS granutherm_io granutherm_common LABELS unit coupling)
add_dependencies(test_thermocouple_placement granutherm)
# Explicit per-step contact conduction (the b1-heat benchmark's pass) against analytic rates.
gt_add_test(NAME test_contact_conduction SOURCES test_contact_conduction.cpp LIBS granutherm_contact_conduction
            LABELS unit coupling)
# Heat in the feed section (issue 7): conduction-only and adiabatic energy accounts, the bridged answers.
gt_add_test(NAME test_feed_heat SOURCES test_feed_heat.cpp LIBS granutherm_coupling granutherm_io granutherm_common
            LABELS unit coupling)
add_dependencies(test_feed_heat granutherm)
# The default case's answers (issue 7): every row of docs/design.md#answers, the enthalpy balance within 2 %.
gt_add_test(NAME test_quickstart SOURCES test_quickstart.cpp LIBS granutherm_io granutherm_common LABELS unit coupling)
add_dependencies(test_quickstart granutherm)
