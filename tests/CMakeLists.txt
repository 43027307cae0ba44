# Test layers are ctest labels: unit, verification, property, regression, studies; `slow` is
# excluded from the default suite (see README).
foreach(area ${CREEPDEM_TEST_AREAS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()
