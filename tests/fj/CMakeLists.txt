# Flat-joint contact model and hybrid FJ/LM assignment.
creepdem_add_test(NAME fj_test
  SOURCES flat_joint_test.cpp hybrid_assignment_test.cpp
  LIBS creepdem::dem
  LABELS unit verification)
