# study: sample genesis, the UCMCT/UCS protocols, study files, and (when present) the results
# and report writers of study/results.* and study/report.*, which are developed in parallel.
set(CREEPDEM_STUDY_SOURCES study_file.cpp genesis.cpp ucmct.cpp record_io.cpp run_driver.cpp
    run_directory.cpp study_overrides.cpp)
set(CREEPDEM_STUDY_RESULTS_FILES results.cpp report.cpp gnuplot.cpp)
set(CREEPDEM_STUDY_HAVE_RESULTS ON)
foreach(f ${CREEPDEM_STUDY_RESULTS_FILES})
  if(NOT EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${f})
    set(CREEPDEM_STUDY_HAVE_RESULTS OFF)
  endif()
endforeach()
if(CREEPDEM_STUDY_HAVE_RESULTS)
  list(APPEND CREEPDEM_STUDY_SOURCES ${CREEPDEM_STUDY_RESULTS_FILES})
endif()
add_library(creepdem_study STATIC ${CREEPDEM_STUDY_SOURCES})
add_library(creepdem::study ALIAS creepdem_study)
target_include_directories(creepdem_study PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(creepdem_study
  PUBLIC creepdem::dem creepdem::io
  PRIVATE creepdem::version tomlplusplus::tomlplusplus spdlog::spdlog fmt::fmt)
if(CREEPDEM_STUDY_HAVE_RESULTS)
  target_compile_definitions(creepdem_study PRIVATE CREEPDEM_HAVE_RESULTS)
endif()
creepdem_set_warnings(creepdem_study)
