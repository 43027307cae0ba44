# Test layers are ctest labels: unit, verification, property, regression, studies; `slow` is
# excluded from the default suite (see README).
foreach(area ${CREEPDEM_TEST_AREAS})
  add_subdirectory(${area})
endforeach()
