# Shared compile options and the one test-registration function.

function(creepdem_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  if(CREEPDEM_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(CREEPDEM_NATIVE)
    target_compile_options(${target} PRIVATE -march=native)
  endif()
endfunction()

# creepdem_add_test(NAME SOURCES a.cpp b.cpp LIBS x y LABELS unit verification)
# One GoogleTest executable; every TEST becomes a ctest entry carrying LABELS.
function(creepdem_add_test)
  cmake_parse_arguments(T "" "NAME;TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  add_executable(${T_NAME} ${T_SOURCES})
  target_link_libraries(${T_NAME} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main)
  creepdem_set_warnings(${T_NAME})
  include(GoogleTest)
  # gtest_discover_tests flattens PROPERTIES into one list: escape the label separators so a
  # test with several labels keeps all of them (and the TIMEOUT after them).
  string(REPLACE ";" "\\;" labels_escaped "${T_LABELS}")
  gtest_discover_tests(${T_NAME}
    WORKING_DIRECTORY ${CMAKE_SOURCE_DIR}
    # One OpenMP thread per test: ctest runs tests side by side on the two cores, and
    # oversubscribed OpenMP barriers cost more than they save. Thread tests set their own count.
    PROPERTIES LABELS "${labels_escaped}" TIMEOUT ${T_TIMEOUT} ENVIRONMENT OMP_NUM_THREADS=1
    DISCOVERY_TIMEOUT 60)
endfunction()
