# Tests of calibrate/ on the synthetic rock model (calibrate/synthetic_model.hpp): validation,
# optimiser convergence, strategies, cache, parallel determinism, identifiability, sweeps.
creepdem_add_test(NAME calibrate_validation_test
  SOURCES validation_test.cpp
  LIBS creepdem::calibrate
  LABELS unit)
creepdem_add_test(NAME calibrate_strategy_test
  SOURCES strategy_test.cpp
  LIBS creepdem::calibrate
  LABELS verification)
