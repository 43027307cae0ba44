cmake_minimum_required(VERSION 3.25)
project(creepdem VERSION 0.1.0 LANGUAGES C CXX)

# creepdem: 2D bonded-particle DEM with rate-process-theory friction for rock creep.
# Dependency direction (one way): rpt (none) <- dem (Eigen, OpenMP) <- io (HDF5) <- study/apps;
# models (SUNDIALS, Ceres) and calibrate (NLopt, Ceres, MPI) call their libraries through
# adapter files of their own.

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

# The static libraries are also linked into the Python module (a shared object).
set(CMAKE_POSITION_INDEPENDENT_CODE ON)

option(CREEPDEM_WERROR "Treat warnings as errors" OFF)
option(CREEPDEM_WITH_MPI "Build the MPI evaluation farm" ON)
option(CREEPDEM_PYTHON "Build the Python module when Python 3 development files and pybind11 are found" ON)
option(CREEPDEM_NATIVE "Tune for this machine's CPU (-march=native)" OFF)

include(cmake/creepdem_helpers.cmake)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(tomlplusplus 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(NLopt 2.7 REQUIRED)
find_package(Ceres 2.1 REQUIRED)
find_package(SUNDIALS 6.4 REQUIRED COMPONENTS cvode nvecserial sunmatrixdense sunlinsoldense)
find_package(GTest 1.12 REQUIRED)
find_package(benchmark REQUIRED)
if(CREEPDEM_WITH_MPI)
  find_package(MPI COMPONENTS CXX)
endif()

# Version string carried into every result file's provenance and the calibration cache
# identity. Written at configure time and again at every build (cmake/write_version.cmake), so
# commits and edits since the last configure are not missed.
set(CREEPDEM_VERSION_HEADER ${CMAKE_BINARY_DIR}/generated/creepdem/version.hpp)
set(CREEPDEM_VERSION_ARGS -DSRC_DIR=${CMAKE_SOURCE_DIR} -DIN=${CMAKE_SOURCE_DIR}/cmake/version.hpp.in
    -DOUT=${CREEPDEM_VERSION_HEADER} -DPROJECT_VERSION=${PROJECT_VERSION} -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
execute_process(COMMAND ${CMAKE_COMMAND} ${CREEPDEM_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake)
add_custom_target(creepdem_version_header
                  COMMAND ${CMAKE_COMMAND} ${CREEPDEM_VERSION_ARGS} -P ${CMAKE_SOURCE_DIR}/cmake/write_version.cmake
                  BYPRODUCTS ${CREEPDEM_VERSION_HEADER}
                  COMMENT "version header")
add_library(creepdem_version INTERFACE)
target_include_directories(creepdem_version INTERFACE $<BUILD_INTERFACE:${CMAKE_BINARY_DIR}/generated>
                                                     $<INSTALL_INTERFACE:include>)
add_dependencies(creepdem_version creepdem_version_header)  # followed by every consumer (CMake >= 3.19)
add_library(creepdem::version ALIAS creepdem_version)

include(CTest)
enable_testing()

# Parts and test areas to build; a subset (e.g. -DCREEPDEM_PARTS="rpt;dem;io") builds faster.
set(CREEPDEM_PARTS "rpt;dem;io;models;discovery;calibrate;study;apps;bench" CACHE STRING "Parts to build")
set(CREEPDEM_TEST_AREAS "dem;fj;rpt;io;models;discovery;study;study_results;calibrate" CACHE STRING "Test areas to build")
foreach(part ${CREEPDEM_PARTS})
  add_subdirectory(${part})
endforeach()
# Python module (python/, docs/python.md): optional, built only when its tools are present.
if(CREEPDEM_PYTHON)
  # Debian's python3-numpy, -pytest and -matplotlib belong to the system interpreter; a python3
  # found first on PATH (pyenv, conda) would not see them. -DPython3_EXECUTABLE=... overrides.
  if(NOT Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 COMPONENTS Interpreter Development.Module)
  if(Python3_Development.Module_FOUND)
    find_package(pybind11 2.10 CONFIG)
  endif()
  if(Python3_Development.Module_FOUND AND pybind11_FOUND AND TARGET creepdem::calibrate_dem
     AND TARGET creepdem::discovery)
    add_subdirectory(python)
  else()
    message(STATUS "creepdem: Python module not built (needs python3-dev, pybind11-dev and the study, "
                   "calibrate and discovery parts)")
  endif()
endif()
include(cmake/creepdem_install.cmake)
if(BUILD_TESTING)
  add_subdirectory(tests)
  add_subdirectory(tests/install)  # needs every part, so not one of CREEPDEM_TEST_AREAS
endif()
