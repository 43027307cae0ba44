# Study layer: schema validation, genesis determinism and targets, the quick study end to end,
# exact resume, LM-ratio comparison (quick specimen in CI; sample1 specimen slow).
creepdem_add_test(NAME study_file_test SOURCES study_file_test.cpp LIBS creepdem::study LABELS unit)
creepdem_add_test(NAME study_genesis_test SOURCES genesis_test.cpp LIBS creepdem::study creepdem::io LABELS unit)
creepdem_add_test(NAME study_drive_control_test SOURCES drive_control_test.cpp LIBS creepdem::study LABELS unit)
creepdem_add_test(NAME study_run_test SOURCES run_test.cpp LIBS creepdem::study creepdem::io LABELS studies)
# test.hold_acceleration: closed-form hold and lab lengths, creep per hold against the
# unaccelerated run, exact resume inside an accelerated hold, input checks (tiny specimen).
creepdem_add_test(NAME study_hold_acceleration_test SOURCES hold_acceleration_test.cpp LIBS creepdem::study creepdem::io LABELS studies verification)
creepdem_add_test(NAME study_lm_ratio_quick_test SOURCES lm_ratio_quick_test.cpp LIBS creepdem::study LABELS studies TIMEOUT 600)
creepdem_add_test(NAME study_lm_ratio_test SOURCES lm_ratio_test.cpp LIBS creepdem::study LABELS studies slow TIMEOUT 1800)
creepdem_add_test(NAME study_cli_test SOURCES cli_test.cpp LIBS creepdem::study LABELS studies)
target_compile_definitions(study_cli_test PRIVATE CREEP_EXE="$<TARGET_FILE:creep>")
add_dependencies(study_cli_test creep)
creepdem_add_test(NAME study_out_safety_test SOURCES out_safety_test.cpp LIBS creepdem::study LABELS studies)
target_compile_definitions(study_out_safety_test PRIVATE CREEP_EXE="$<TARGET_FILE:creep>")
add_dependencies(study_out_safety_test creep)
creepdem_add_test(NAME study_disk_full_test SOURCES disk_full_test.cpp LIBS creepdem::study creepdem::io LABELS studies)
target_compile_definitions(study_disk_full_test PRIVATE CREEP_EXE="$<TARGET_FILE:creep>")
add_dependencies(study_disk_full_test creep)
creepdem_add_test(NAME study_checkpoint_integrity_test SOURCES checkpoint_integrity_test.cpp LIBS creepdem::study creepdem::io LABELS regression)
creepdem_add_test(NAME study_scale_test SOURCES study_scale_test.cpp LIBS creepdem::study LABELS unit)
# Standard bonded-material tests: closed-form boundary checks and the quick specimen.
creepdem_add_test(NAME study_standard_tests SOURCES standard_tests.cpp confined_creep_test.cpp strength_scatter_test.cpp LIBS creepdem::study creepdem::models LABELS verification studies TIMEOUT 900)
creepdem_add_test(NAME study_parallel_bond_test SOURCES parallel_bond_study_test.cpp LIBS creepdem::study LABELS studies)
creepdem_add_test(NAME study_fuzz_test SOURCES study_fuzz_test.cpp LIBS creepdem::study LABELS property)
# study/run_cache.hpp: keys and the cache hit (no DEM run).
creepdem_add_test(NAME study_run_cache_test SOURCES run_cache_test.cpp LIBS creepdem::study creepdem::io LABELS unit)
# compare --study: DEM run once, then reused from the cache; ranking table; tertiary hold;
# bad input. One DEM run of the tiny study (seconds) and four compare calls.
if(TARGET compare)
  creepdem_add_test(NAME study_compare_study_test SOURCES compare_study_test.cpp
    LIBS creepdem::study creepdem::io LABELS regression TIMEOUT 300)
  target_compile_definitions(study_compare_study_test PRIVATE COMPARE_EXE="$<TARGET_FILE:compare>")
  add_dependencies(study_compare_study_test compare)
endif()
# Static fatigue: the ln t_f fit against closed forms, bad input, and failure-time ordering on
# the tiny specimen with stress corrosion.
creepdem_add_test(NAME study_static_fatigue_test SOURCES static_fatigue_test.cpp LIBS creepdem::study LABELS unit property studies)
target_compile_definitions(study_static_fatigue_test PRIVATE CREEP_EXE="$<TARGET_FILE:creep>")
add_dependencies(study_static_fatigue_test creep)
creepdem_add_test(NAME study_viscous_bond_test SOURCES viscous_bond_study_test.cpp LIBS creepdem::study LABELS studies)
