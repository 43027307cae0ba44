# rpt laws against closed forms. unit: each law on its own; verification: the exact creep update
# against RK4 and the 1-DOF block against the Eyring rate and the stability limits.
creepdem_add_test(NAME rpt_unit_tests
  SOURCES eyring_test.cpp velocity_friction_test.cpp friction_laws_test.cpp
  LIBS creepdem::rpt
  LABELS unit)
creepdem_add_test(NAME rpt_verification_tests
  SOURCES creep_slip_test.cpp block_test.cpp
  LIBS creepdem::rpt
  LABELS verification)

# Prints the dt sweep quoted in docs/rpt.md; run by hand, not a test.
add_executable(rpt_dt_sweep dt_sweep.cpp)
target_link_libraries(rpt_dt_sweep PRIVATE creepdem::rpt)
creepdem_set_warnings(rpt_dt_sweep)
