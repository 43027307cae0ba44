# study results: record archive, HDF5 + XDMF layout, report, rate estimator, gnuplot adapter.
# The study/ sources are compiled here directly (not through creepdem_study), so these tests
# build while the rest of study/ is being written. Suites are named StudyResults*.
add_library(creepdem_study_results_under_test STATIC
  ${PROJECT_SOURCE_DIR}/study/results.cpp
  ${PROJECT_SOURCE_DIR}/study/report.cpp
  ${PROJECT_SOURCE_DIR}/study/gnuplot.cpp)
target_include_directories(creepdem_study_results_under_test PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(creepdem_study_results_under_test PUBLIC creepdem::dem creepdem::io fmt::fmt)
creepdem_set_warnings(creepdem_study_results_under_test)

creepdem_add_test(NAME test_study_results SOURCES test_results.cpp synthetic_record.hpp
                  LIBS creepdem_study_results_under_test LABELS unit)
creepdem_add_test(NAME test_study_report SOURCES test_report.cpp synthetic_record.hpp
                  LIBS creepdem_study_results_under_test LABELS regression)
