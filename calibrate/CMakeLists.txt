# calibrate: DEM micro-parameter calibration against a black-box Model (objective.hpp).
# Third-party libraries only through their adapter files: nlopt_adapter.cpp (NLopt),
# ceres_adapter.cpp (Ceres), identifiability.cpp (Eigen), mpi_farm.cpp (MPI, own target so
# that non-MPI users do not link it).
find_package(Threads REQUIRED)
add_library(creepdem_calibrate STATIC
  problem.cpp
  cache.cpp
  csv.cpp
  executor.cpp
  evaluator.cpp
  eta.cpp
  nlopt_adapter.cpp
  ceres_adapter.cpp
  staged.cpp
  newton.cpp
  identifiability.cpp
  calibration.cpp
  sweep.cpp
  synthetic_model.cpp
  trace_io.cpp
)
target_include_directories(creepdem_calibrate PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(creepdem_calibrate
  PUBLIC creepdem_version
  PRIVATE NLopt::nlopt Ceres::ceres Eigen3::Eigen Threads::Threads)
creepdem_set_warnings(creepdem_calibrate)
# GCC 12 reports -Wrestrict inside libstdc++'s operator+(const char*, std::string&&) at -O2, a
# known false positive (GCC bug 105651); silenced for this target only.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  target_compile_options(creepdem_calibrate PRIVATE -Wno-restrict)
endif()
add_library(creepdem::calibrate ALIAS creepdem_calibrate)

if(CREEPDEM_WITH_MPI AND TARGET MPI::MPI_CXX)
  add_library(creepdem_calibrate_mpi STATIC mpi_farm.cpp)
  target_include_directories(creepdem_calibrate_mpi PUBLIC ${PROJECT_SOURCE_DIR})
  target_link_libraries(creepdem_calibrate_mpi PUBLIC creepdem_calibrate PRIVATE MPI::MPI_CXX)
  creepdem_set_warnings(creepdem_calibrate_mpi)
  add_library(creepdem::calibrate_mpi ALIAS creepdem_calibrate_mpi)
endif()
add_subdirectory(dem)
