# models: continuum creep models (Burgers, Norton-Burgers, damage-Burgers) integrated with
# SUNDIALS CVODE, lab-data ingestion and segmentation, Ceres fitting, and the compare /
# virtual-lab CLIs. Third-party libraries are reached only through their adapter files:
#   sundials/cvode_integrator.cpp (SUNDIALS), fit/ceres_fit.cpp (Ceres),
#   lab/toml_input.cpp (toml++), report/gnuplot.cpp (gnuplot process), cli/*.cpp (CLI11).
add_library(creepdem_models STATIC
  piecewise_linear.cpp
  creep_model.cpp
  burgers.cpp
  damage_burgers.cpp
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
)
target_include_directories(creepdem_models PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(creepdem_models
  PUBLIC creepdem_version
  PRIVATE Ceres::ceres tomlplusplus::tomlplusplus SUNDIALS::cvode SUNDIALS::nvecserial SUNDIALS::sunmatrixdense SUNDIALS::sunlinsoldense)
creepdem_set_warnings(creepdem_models)
add_library(creepdem::models ALIAS creepdem_models)
