# Unit tests of the algorithm core (no SystemC: gtest_main supplies main()).
add_executable(core_tests
  core/magnification_test.cpp
  core/mapping_test.cpp
  core/interpolator_test.cpp
  core/correction_test.cpp)
target_link_libraries(core_tests PRIVATE lensvp_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)

# The command-line tool, driven as a user would.
add_test(NAME cli.smoke COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.cmake)

if(LENSVP_BENCHMARKS)
  add_subdirectory(bench)
endif()
