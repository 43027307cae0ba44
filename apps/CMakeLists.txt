# command-line programs
if(TARGET creepdem::study)
  add_executable(creep creep.cpp)
  target_link_libraries(creep PRIVATE creepdem::study CLI11::CLI11 fmt::fmt OpenMP::OpenMP_CXX)
  creepdem_set_warnings(creep)
endif()

# sweep: parameter sweeps of a study on the DEM (default: the LM-to-FJ ratio, seed Fig. 8). Its
# library part lives in calibrate/dem/ beside the DEM calibration model and its parameter table.
if(TARGET creepdem::calibrate_dem)
  add_library(creepdem_sweep STATIC ${PROJECT_SOURCE_DIR}/calibrate/dem/lm_ratio_sweep.cpp)
  target_include_directories(creepdem_sweep PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(creepdem_sweep
    PUBLIC creepdem::calibrate creepdem::calibrate_dem creepdem::study
    PRIVATE creepdem::version OpenMP::OpenMP_CXX)
  creepdem_set_warnings(creepdem_sweep)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(creepdem_sweep PRIVATE -Wno-restrict)  # GCC bug 105651
  endif()
  add_library(creepdem::sweep ALIAS creepdem_sweep)

  add_executable(sweep sweep.cpp)
  target_link_libraries(sweep PRIVATE creepdem::sweep creepdem::calibrate_dem CLI11::CLI11 OpenMP::OpenMP_CXX)
  if(TARGET creepdem::calibrate_mpi)
    target_link_libraries(sweep PRIVATE creepdem::calibrate_mpi)
    target_compile_definitions(sweep PRIVATE CREEPDEM_HAVE_MPI)
  endif()
  creepdem_set_warnings(sweep)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(sweep PRIVATE -Wno-restrict)
  endif()
endif()
