# The DEM side of calibration: the table of study parameters and responses (parameters.cpp),
# the study's UCS test as a calibrate::Model, the [calibration] table reader (toml++), and the
# `calibrate` CLI (the main job).
add_library(creepdem_calibrate_dem STATIC parameters.cpp dem_model.cpp calibration_file.cpp)
target_include_directories(creepdem_calibrate_dem PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(creepdem_calibrate_dem
  PUBLIC creepdem::calibrate creepdem::study creepdem::version
  PRIVATE tomlplusplus::tomlplusplus OpenMP::OpenMP_CXX)
creepdem_set_warnings(creepdem_calibrate_dem)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(creepdem_calibrate_dem PRIVATE -Wno-restrict)  # GCC bug 105651
endif()
add_library(creepdem::calibrate_dem ALIAS creepdem_calibrate_dem)

add_executable(calibrate_cli calibrate_main.cpp)
set_target_properties(calibrate_cli PROPERTIES OUTPUT_NAME calibrate
                      RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/apps)
target_link_libraries(calibrate_cli PRIVATE creepdem::calibrate_dem CLI11::CLI11 OpenMP::OpenMP_CXX)
if(TARGET creepdem::calibrate_mpi)
  target_link_libraries(calibrate_cli PRIVATE creepdem::calibrate_mpi)
  target_compile_definitions(calibrate_cli PRIVATE CREEPDEM_HAVE_MPI)
endif()
creepdem_set_warnings(calibrate_cli)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(calibrate_cli PRIVATE -Wno-restrict)
endif()
