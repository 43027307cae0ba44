# io: HDF5 side of checkpoints and results (docs/io.md), the atomic file writer and the gnuplot
# adapter (a child process, no library). HDF5 stays private: no public header
# includes hdf5.h, and only h5_handles.cpp calls it.
add_library(creepdem_io h5_handles.cpp h5_archive.cpp output_dir.cpp atomic_file.cpp gnuplot.cpp)
add_library(creepdem::io ALIAS creepdem_io)
target_include_directories(creepdem_io PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}> $<INSTALL_INTERFACE:include>)
if(TARGET hdf5::hdf5)
  target_link_libraries(creepdem_io PRIVATE hdf5::hdf5)
else()
  target_include_directories(creepdem_io SYSTEM PRIVATE ${HDF5_INCLUDE_DIRS})
  target_compile_definitions(creepdem_io PRIVATE ${HDF5_DEFINITIONS})
  target_link_libraries(creepdem_io PRIVATE ${HDF5_LIBRARIES})
endif()
# dem/archive.hpp is header-only and reached through the include dir above; link the dem
# target once it exists so its usage requirements follow.
if(TARGET creepdem::dem)
  target_link_libraries(creepdem_io PUBLIC creepdem::dem)
endif()
creepdem_set_warnings(creepdem_io)
