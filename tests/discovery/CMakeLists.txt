# Tests of discovery/: statistics against closed forms, hidden effects in virtual-lab records
# (one test per effect and magnitude), negative controls, the CLI on the real salt test.
creepdem_add_test(NAME discovery_hidden_effect_test
  SOURCES hidden_effect_test.cpp
  LIBS creepdem::discovery
  LABELS verification
  TIMEOUT 120)
target_compile_definitions(discovery_hidden_effect_test PRIVATE CREEPDEM_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
