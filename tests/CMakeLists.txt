# Unit tests of the algorithm core (no SystemC: gtest_main supplies main()).
add_executable(core_tests
  core/magnification_test.cpp
  core/mapping_test.cpp
  core/interpolator_test.cpp
  core/correction_test.cpp)
target_link_libraries(core_tests PRIVATE lensvp_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# A SystemC test binary: lensvp_add_sc_test(NAME sources... LIBS libs...).  Each test is
# its own ctest entry (own process), as SystemC elaborates once per process.
add_library(sc_gtest_main STATIC support/sc_gtest_main.cpp)
target_link_libraries(sc_gtest_main PUBLIC GTest::gtest PkgConfig::SYSTEMC)
function(lensvp_add_sc_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE sc_gtest_main ${T_LIBS})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

# The command-line tool, driven as a user would.
add_test(NAME cli.smoke COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.cmake)

if(LENSVP_BENCHMARKS)
  add_subdirectory(bench)
endif()
