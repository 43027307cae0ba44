# rpt: rate process theory (Eyring) friction and creep-slip laws. No third-party dependency.
# The per-contact update() functions are inline in the headers; the library holds validation,
# naming and the one-off computation of the law's constants.
add_library(creepdem_rpt STATIC
  eyring.cpp
  velocity_friction.cpp
  creep_slip_friction.cpp
  friction_laws.cpp)
target_include_directories(creepdem_rpt PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
target_compile_features(creepdem_rpt PUBLIC cxx_std_20)
# So shared libraries (e.g. a future Python module) can link it.
set_target_properties(creepdem_rpt PROPERTIES POSITION_INDEPENDENT_CODE ON)
creepdem_set_warnings(creepdem_rpt)
add_library(creepdem::rpt ALIAS creepdem_rpt)
