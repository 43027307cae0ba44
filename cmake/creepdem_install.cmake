# `cmake --install` of the C++ package (docs/python.md, "C++ package"): headers of the public
# layers, their static libraries and creepdemConfig.cmake, so a downstream project can write
#   find_package(creepdem REQUIRED)
#   target_link_libraries(app PRIVATE creepdem::dem)   # or creepdem::rpt, ::io, ::study
# The libraries are static, so the config also finds what they link privately (HDF5,
# toml++, spdlog, fmt).
include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

set(creepdem_exported creepdem_version)
set(creepdem_header_dirs "")
foreach(part rpt dem io study)
  if(TARGET creepdem_${part})
    set_target_properties(creepdem_${part} PROPERTIES EXPORT_NAME ${part})
    list(APPEND creepdem_exported creepdem_${part})
    list(APPEND creepdem_header_dirs ${part})
  endif()
endforeach()
set_target_properties(creepdem_version PROPERTIES EXPORT_NAME version)

install(TARGETS ${creepdem_exported} EXPORT creepdemTargets COMPONENT devel
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
        INCLUDES DESTINATION include)
foreach(dir ${creepdem_header_dirs})
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/${dir}/ DESTINATION include/${dir} COMPONENT devel
          FILES_MATCHING PATTERN "*.hpp")
endforeach()
install(FILES ${CREEPDEM_VERSION_HEADER} DESTINATION include/creepdem COMPONENT devel)

set(creepdem_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/creepdem)
install(EXPORT creepdemTargets NAMESPACE creepdem:: DESTINATION ${creepdem_cmake_dir} COMPONENT devel)
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/creepdemConfig.cmake.in
                              ${CMAKE_BINARY_DIR}/cmake/creepdemConfig.cmake
                              INSTALL_DESTINATION ${creepdem_cmake_dir})
write_basic_package_version_file(${CMAKE_BINARY_DIR}/cmake/creepdemConfigVersion.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_BINARY_DIR}/cmake/creepdemConfig.cmake ${CMAKE_BINARY_DIR}/cmake/creepdemConfigVersion.cmake
        DESTINATION ${creepdem_cmake_dir} COMPONENT devel)
