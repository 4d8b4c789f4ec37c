# The simulator's entry point: the `lensvp` command.
add_executable(lensvp cli/main.cpp cli/cmd_lut.cpp cli/cmd_correct.cpp cli/image_io.cpp)
target_include_directories(lensvp PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp PRIVATE lensvp_core CLI11::CLI11 nlohmann_json::nlohmann_json)
set_target_properties(lensvp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
