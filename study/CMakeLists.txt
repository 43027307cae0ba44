# study: sample genesis, the UCMCT/UCS protocols, the standard bonded-material tests and static
# fatigue, study files, the run cache, the results (HDF5 + XDMF) and report writers.
set(CREEPDEM_STUDY_SOURCES study_file.cpp genesis.cpp ucmct.cpp record_io.cpp run_driver.cpp
    drive_control.cpp standard_tests.cpp static_fatigue.cpp run_directory.cpp study_overrides.cpp results.cpp report.cpp
    run_cache.cpp)
add_library(creepdem_study STATIC ${CREEPDEM_STUDY_SOURCES})
add_library(creepdem::study ALIAS creepdem_study)
target_include_directories(creepdem_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(creepdem_study
  PUBLIC creepdem::dem creepdem::io
  PRIVATE creepdem::version tomlplusplus::tomlplusplus spdlog::spdlog fmt::fmt)
creepdem_set_warnings(creepdem_study)
