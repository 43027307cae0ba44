# Tests of discovery/: statistics against closed forms, hidden effects in virtual-lab records
# (one test per effect and magnitude), negative controls, the CLI on the real salt test.
creepdem_add_test(NAME discovery_hidden_effect_test
  SOURCES hidden_effect_test.cpp
  LIBS creepdem::discovery
  LABELS verification
  TIMEOUT 900)  # 20-60 s each on an idle 2-core machine; a loaded one needs more
target_compile_definitions(discovery_hidden_effect_test PRIVATE CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The report's tabulate and write steps on a hand-made result (no fit, milliseconds).
creepdem_add_test(NAME discovery_report_test
  SOURCES report_test.cpp
  LIBS creepdem::discovery
  LABELS unit)
creepdem_add_test(NAME discovery_statistics_test
  SOURCES statistics_test.cpp
  LIBS creepdem::discovery
  LABELS verification)
# The `discover` program (apps/discover.cpp): built with apps/ in CREEPDEM_PARTS.
if(TARGET discover)
  creepdem_add_test(NAME discovery_cli_test
    SOURCES cli_test.cpp
    LIBS creepdem::discovery
    LABELS verification)
  target_compile_definitions(discovery_cli_test PRIVATE
    CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    DISCOVERY_DISCOVER_EXE="$<TARGET_FILE:discover>")
  add_dependencies(discovery_cli_test discover)
endif()
# ~60 records: minutes, so not in CI.
creepdem_add_test(NAME discovery_false_positive_test
  SOURCES false_positive_test.cpp
  LIBS creepdem::discovery
  LABELS slow
  TIMEOUT 3600)
target_compile_definitions(discovery_false_positive_test PRIVATE CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# DEM path (docs/discovery.md "DEM path"): needs study/ in the build.
if(TARGET creepdem::study)
  creepdem_add_test(NAME discovery_dem_schema_test
    SOURCES dem_schema_test.cpp
    LIBS creepdem::discovery
    LABELS unit)
  target_compile_definitions(discovery_dem_schema_test PRIVATE CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # Four DEM runs of the tiny study (~90 balls): seconds.
  creepdem_add_test(NAME discovery_dem_base_test
    SOURCES dem_base_test.cpp
    LIBS creepdem::discovery
    LABELS studies)
  # Input errors (no DEM run) and the disk cache (one DEM run of the tiny study, seconds).
  if(TARGET discover)
    creepdem_add_test(NAME discovery_dem_cli_test
      SOURCES dem_cli_test.cpp
      LIBS creepdem::discovery
      LABELS unit studies)
    target_compile_definitions(discovery_dem_cli_test PRIVATE
      CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
      DISCOVERY_DISCOVER_EXE="$<TARGET_FILE:discover>")
    add_dependencies(discovery_dem_cli_test discover)
  endif()
  # ~30 DEM runs of the 4-stage quick study (8-15 s each): ~6 min, so not in CI.
  creepdem_add_test(NAME discovery_dem_hidden_effect_test
    SOURCES dem_hidden_effect_test.cpp
    LIBS creepdem::discovery
    LABELS slow
    TIMEOUT 3600)
  target_compile_definitions(discovery_dem_hidden_effect_test PRIVATE CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
endif()
# Fixed-interval logging (ramps between samples) and extreme inputs given to the library.
creepdem_add_test(NAME discovery_robust_test
  SOURCES robust_test.cpp
  LIBS creepdem::discovery
  LABELS regression)
target_compile_definitions(discovery_robust_test PRIVATE CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The transient-effect and two-effect cases of discovery_hidden_effect_test take minutes each
# (8 candidates, two or three rounds): label them slow, after the helper's labels.
set(_transient_labels ${CMAKE_CURRENT_BINARY_DIR}/discovery_hidden_transient_labels.cmake)
file(WRITE ${_transient_labels}
  "foreach(t IN LISTS discovery_hidden_effect_test_TESTS)\n"
  "  if(t MATCHES \"transient|TwoEffects\")\n"
  "    set_tests_properties(\${t} PROPERTIES LABELS slow TIMEOUT 3600)\n"
  "  endif()\n"
  "endforeach()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_transient_labels})
# The DEM base fit recovering a DEM record's time scale and tensile strength (16 DEM runs of
# the tiny specimen, about a minute): label slow.
if(TARGET creepdem::study)
  creepdem_add_test(NAME discovery_dem_base_fit_test
    SOURCES dem_base_fit_test.cpp
    LIBS creepdem::discovery
    LABELS slow
    TIMEOUT 1800)
endif()
