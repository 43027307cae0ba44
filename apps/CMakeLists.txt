# The command-line programs: every program's main() is here, and only main()s (what they drive
# lives in the libraries, so dependencies point one way: apps -> libraries). Each program is
# built when the parts it needs are (CREEPDEM_PARTS); the executables land in <build>/apps/.
# Each target is named as its program, so `cmake --build build --target calibrate` builds the
# program (under the Makefile generator a name with no target would be taken for the build
# directory of that name and silently do nothing).

function(creepdem_app target output)
  add_executable(${target} ${ARGN})
  set_target_properties(${target} PROPERTIES OUTPUT_NAME ${output})
  creepdem_set_warnings(${target})
endfunction()

# The programs of calibrate/dem/: the evaluation farm when MPI is built (`mpirun -n K
# calibrate|sweep ...`), and GCC 12's false -Wrestrict in libstdc++'s string operator+ at -O2
# (GCC bug 105651) silenced as in their libraries.
function(creepdem_calibrate_app target)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(TARGET creepdem::calibrate_mpi)
    target_link_libraries(${target} PRIVATE creepdem::calibrate_mpi)
    target_compile_definitions(${target} PRIVATE CREEPDEM_HAVE_MPI)
  endif()
endfunction()

# creep: genesis, the creep test (UCMCT), UCS and the standard tests of a study.
if(TARGET creepdem::study)
  creepdem_app(creep creep creep.cpp)
  target_link_libraries(creep PRIVATE creepdem::study CLI11::CLI11 fmt::fmt OpenMP::OpenMP_CXX)
endif()

# calibrate (the main job) and sweep: the DEM side of calibration (calibrate/dem/).
if(TARGET creepdem::calibrate_dem)
  creepdem_app(calibrate calibrate calibrate.cpp)
  target_link_libraries(calibrate PRIVATE creepdem::calibrate_dem CLI11::CLI11 OpenMP::OpenMP_CXX)
  creepdem_calibrate_app(calibrate)

  creepdem_app(sweep sweep sweep.cpp)
  target_link_libraries(sweep PRIVATE creepdem::sweep creepdem::calibrate_dem CLI11::CLI11 OpenMP::OpenMP_CXX)
  creepdem_calibrate_app(sweep)
endif()

# compare and virtual-lab: the continuum creep models (models/).
if(TARGET creepdem::models)
  creepdem_app(compare compare compare.cpp)
  target_link_libraries(compare PRIVATE creepdem::models creepdem::io CLI11::CLI11)
  # `compare --study` runs (or reuses) the study's DEM creep test through study/run_cache.hpp:
  # only the program links study/, the models library stays free of it.
  if(TARGET creepdem::study)
    target_link_libraries(compare PRIVATE creepdem::study)
    target_compile_definitions(compare PRIVATE CREEPDEM_HAVE_STUDY)
  endif()

  creepdem_app(virtual-lab virtual-lab virtual_lab.cpp)
  target_link_libraries(virtual-lab PRIVATE creepdem::models CLI11::CLI11)
endif()

# discover: discrepancy discovery (discovery/), with the DEM base when study/ is built
# (CREEPDEM_HAVE_DEM_BASE comes with creepdem::discovery).
if(TARGET creepdem::discovery)
  creepdem_app(discover discover discover.cpp)
  target_link_libraries(discover PRIVATE creepdem::discovery CLI11::CLI11)
endif()
