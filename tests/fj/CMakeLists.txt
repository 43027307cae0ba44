# Flat-joint contact model and hybrid FJ/LM assignment. The model sources are compiled into the
# test directly so the suite does not depend on the state of the creepdem_dem target.
creepdem_add_test(NAME fj_test
  SOURCES flat_joint_test.cpp hybrid_assignment_test.cpp
          ${PROJECT_SOURCE_DIR}/dem/flat_joint.cpp
          ${PROJECT_SOURCE_DIR}/dem/hybrid_assignment.cpp
  LIBS Eigen3::Eigen creepdem::rpt
  LABELS unit verification)
target_include_directories(fj_test PRIVATE ${PROJECT_SOURCE_DIR})
