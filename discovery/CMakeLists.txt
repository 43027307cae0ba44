# discovery: the discrepancy workflow (docs/discovery.md) on top of models/. Third-party code is
# reached only through models/ (Ceres, SUNDIALS) and io/ (gnuplot); the `discover` program is
# in apps/.
add_library(creepdem_discovery STATIC
  statistics.cpp
  effects.cpp
  base_model.cpp
  discover.cpp
  report.cpp
)
target_include_directories(creepdem_discovery PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(creepdem_discovery PUBLIC creepdem::models creepdem::io)
# The DEM base (dem_base.*) runs creep studies: built when study/ and calibrate/ are built.
if("study" IN_LIST CREEPDEM_PARTS AND "calibrate" IN_LIST CREEPDEM_PARTS)
  target_sources(creepdem_discovery PRIVATE dem_base.cpp)
  # The base fit varies a strength through calibrate/dem/parameters.hpp (the one table).
  target_link_libraries(creepdem_discovery PUBLIC creepdem::study creepdem::calibrate_dem)
  target_compile_definitions(creepdem_discovery PUBLIC CREEPDEM_HAVE_DEM_BASE)
endif()
creepdem_set_warnings(creepdem_discovery)
add_library(creepdem::discovery ALIAS creepdem_discovery)
