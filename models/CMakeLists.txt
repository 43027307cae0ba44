# models: continuum creep models (Burgers, Norton-Burgers, damage-Burgers) integrated with
# SUNDIALS CVODE, lab-data ingestion and segmentation, Ceres fitting, and the compare /
# virtual-lab CLIs. Third-party libraries are reached only through their adapter files:
#   sundials/cvode_integrator.cpp (SUNDIALS), fit/ceres_fit.cpp (Ceres),
#   lab/toml_input.cpp (toml++), cli/*.cpp (CLI11); gnuplot through io/gnuplot.hpp.
add_library(creepdem_models STATIC
  piecewise_linear.cpp
  creep_model.cpp
  burgers.cpp
  damage_burgers.cpp
  transient.cpp
  model_registry.cpp
  simulate.cpp
  sundials/cvode_integrator.cpp
  lab/units.cpp
  lab/csv_reader.cpp
  lab/schedule.cpp
  lab/segmentation.cpp
  lab/toml_input.cpp
  fit/goodness.cpp
  fit/ceres_fit.cpp
  fit/hold_from_rest.cpp
  effect_burgers.cpp
  virtual_lab.cpp
  report/reference.cpp
  report/dem_reference.cpp
  report/compare.cpp
  report/compare_write.cpp
)
target_include_directories(creepdem_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(creepdem_models
  PUBLIC creepdem_version
  PRIVATE creepdem::io Ceres::ceres tomlplusplus::tomlplusplus SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
creepdem_set_warnings(creepdem_models)
add_library(creepdem::models ALIAS creepdem_models)

# Target names carry the area prefix (project-wide uniqueness); the programs are `compare` and
# `virtual-lab`.
add_executable(models_compare cli/compare.cpp)
set_target_properties(models_compare PROPERTIES OUTPUT_NAME compare)
target_link_libraries(models_compare PRIVATE creepdem::models CLI11::CLI11)
# `compare --study` runs (or reuses) the study's DEM creep test through study/run_cache.hpp:
# only the program links study/, the models library stays free of it (as discover's DEM base).
if("study" IN_LIST CREEPDEM_PARTS)
  target_link_libraries(models_compare PRIVATE creepdem::study)
  target_compile_definitions(models_compare PRIVATE CREEPDEM_HAVE_STUDY)
endif()
creepdem_set_warnings(models_compare)

add_executable(models_virtual_lab cli/virtual_lab.cpp)
set_target_properties(models_virtual_lab PROPERTIES OUTPUT_NAME virtual-lab)
target_link_libraries(models_virtual_lab PRIVATE creepdem::models CLI11::CLI11)
creepdem_set_warnings(models_virtual_lab)
