# Flat-joint contact model and hybrid FJ/LM assignment. The model sources are compiled into the
# test directly so the suite does not depend on the state of the creepdem_dem target.
creepdem_add_test(NAME fj_test
  SOURCES flat_joint_test.cpp hybrid_assignment_test.cpp
          ${PROJECT_SOURCE_DIR}/dem/flat_joint.cpp
          ${PROJECT_SOURCE_DIR}/dem/hybrid_assignment.cpp
  LIBS Eigen3::Eigen creepdem::rpt
  LABELS unit verification)
target_include_directories(fj_test PRIVATE ${PROJECT_SOURCE_DIR})

# creepdem_add_test hands LABELS to gtest_discover_tests unquoted, so only the first label
# survives discovery. Re-label the discovered tests (list fj_test_TESTS, set by the discovery
# include that runs just before this one) with both labels.
set(_fj_labels_file ${CMAKE_CURRENT_BINARY_DIR}/fj_test_labels.cmake)
file(WRITE ${_fj_labels_file}
  "if(DEFINED fj_test_TESTS)\n"
  "  set_tests_properties(\${fj_test_TESTS} PROPERTIES LABELS \"unit;verification\")\n"
  "endif()\n")
set_property(DIRECTORY APPEND PROPERTY TEST_INCLUDE_FILES ${_fj_labels_file})
