# models: continuum creep models (Burgers, Norton-Burgers, damage-Burgers) integrated with
# SUNDIALS CVODE, lab-data ingestion and segmentation, Ceres fitting, the virtual lab and the
# comparison report (the `compare` and `virtual-lab` programs are in apps/). Third-party
# libraries are reached only through their adapter files:
#   sundials/cvode_integrator.cpp (SUNDIALS), fit/ceres_fit.cpp (Ceres),
#   lab/toml_input.cpp (toml++); gnuplot through io/gnuplot.hpp.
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
