# ember_test(NAME SOURCES a.cpp b.cpp LIBS ember_dem ...): one GoogleTest executable, its tests
# registered with CTest one by one. Tests run from the test source folder's data via EMBER_SOURCE_DIR.
function(ember_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE EMBER_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                                             EMBER_BINARY_DIR="${PROJECT_BINARY_DIR}")
  # ctest -j2 runs two test processes on two cores: threads that spin while waiting for their
  # team would then starve each other, so the tests' threads sleep instead.
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES ENVIRONMENT "OMP_WAIT_POLICY=PASSIVE")
endfunction()

set(EMBER_TEST_DIRS unit/core unit/config unit/mesh unit/dem unit/io verification/dem app
    unit/cfd verification/cfd unit/coupling verification/coupling
    CACHE STRING "Test folders to build (a subset speeds up work on one module)")
foreach(dir ${EMBER_TEST_DIRS})
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
