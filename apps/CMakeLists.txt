# command-line programs
if(TARGET creepdem::study)
  add_executable(creep creep.cpp)
  target_link_libraries(creep PRIVATE creepdem::study CLI11::CLI11 fmt::fmt OpenMP::OpenMP_CXX)
  creepdem_set_warnings(creep)
endif()
