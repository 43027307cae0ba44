# Study layer: schema validation, genesis determinism and targets, the quick study end to end,
# exact resume, LM-ratio comparison (quick specimen in CI; sample1 specimen slow).
creepdem_add_test(NAME study_file_test SOURCES study_file_test.cpp LIBS creepdem::study LABELS unit)
creepdem_add_test(NAME study_genesis_test SOURCES genesis_test.cpp LIBS creepdem::study creepdem::io LABELS unit)
creepdem_add_test(NAME study_run_test SOURCES run_test.cpp LIBS creepdem::study creepdem::io LABELS studies)
creepdem_add_test(NAME study_lm_ratio_quick_test SOURCES lm_ratio_quick_test.cpp LIBS creepdem::study LABELS studies TIMEOUT 600)
creepdem_add_test(NAME study_lm_ratio_test SOURCES lm_ratio_test.cpp LIBS creepdem::study LABELS studies slow TIMEOUT 1800)
creepdem_add_test(NAME study_cli_test SOURCES cli_test.cpp LIBS creepdem::study LABELS studies)
target_compile_definitions(study_cli_test PRIVATE CREEP_EXE="$<TARGET_FILE:creep>")
add_dependencies(study_cli_test creep)
# Standard bonded-material tests: closed-form boundary checks and the quick specimen.
creepdem_add_test(NAME study_standard_tests SOURCES standard_tests.cpp confined_creep_test.cpp strength_scatter_test.cpp LIBS creepdem::study creepdem::models LABELS verification studies TIMEOUT 900)
