# study results: record archive, HDF5 + XDMF layout, report, rate estimator, gnuplot adapter.
# Suites are named StudyResults*.

creepdem_add_test(NAME test_study_results SOURCES test_results.cpp synthetic_record.hpp
                  LIBS creepdem::study LABELS unit)
creepdem_add_test(NAME test_study_report SOURCES test_report.cpp synthetic_record.hpp
                  LIBS creepdem::study LABELS regression)
