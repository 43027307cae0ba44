# dem: the engine. Depends on Eigen, OpenMP and the rpt laws only.
add_library(creepdem_dem STATIC
  contact_models/linear.cpp
  simulation.cpp
  neighbour_list.cpp
  walls.cpp
  measurement.cpp
  energy.cpp
  integrator.cpp
  checkpoint.cpp
  checkpoint_check.cpp
  packing_io.cpp
  contact_models/flat_joint.cpp
  contact_models/parallel_bond.cpp
  contact_models/viscous_bond.cpp
  hybrid_assignment.cpp)
target_include_directories(creepdem_dem PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_link_libraries(creepdem_dem PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX creepdem::rpt)
creepdem_set_warnings(creepdem_dem)
add_library(creepdem::dem ALIAS creepdem_dem)
