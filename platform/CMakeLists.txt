# The boards as elaborated, drawn (lensvp run --diagram).
add_library(lensvp_diagram STATIC diagram/board_diagram.cpp)
target_include_directories(lensvp_diagram PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_diagram PUBLIC lensvp_models)

# What every board offers `lensvp run`: the board interface, parameters shared by the boards,
# board files (yaml-cpp), the stats pieces more than one board reports.
find_package(yaml-cpp REQUIRED)
add_library(lensvp_board STATIC board/board.cpp board/board_params.cpp board/board_file.cpp board/report.cpp)
target_include_directories(lensvp_board PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_board PUBLIC lensvp_models lensvp_diagram yaml-cpp)

# The boards: what is instantiated and how it is wired.
add_library(lensvp_rc100 STATIC rc100/rc100.cpp rc100/rc100_board.cpp rc100/boot_master.cpp rc100/fw_cpu.cpp
            rc100/keyboard.cpp rc100/key_script.cpp)
target_include_directories(lensvp_rc100 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_rc100 PUBLIC lensvp_models lensvp_fw lensvp_board)

add_library(lensvp_hd720 STATIC hd720/hd720.cpp hd720/hd720_board.cpp)
target_include_directories(lensvp_hd720 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_hd720 PUBLIC lensvp_resampling_unit lensvp_board)

# The registry of boards by name (a new board: one line in board_registry.cpp).
add_library(lensvp_boards STATIC board/board_registry.cpp)
target_link_libraries(lensvp_boards PUBLIC lensvp_rc100 lensvp_hd720)

# The simulator's entry point: every command, as lensvp-main (run through the `lensvp` launcher below).
add_executable(lensvp_main cli/main.cpp cli/cmd_lut.cpp cli/cmd_correct.cpp cli/cmd_run.cpp cli/cmd_params.cpp cli/board_options.cpp cli/run_common.cpp
               cli/image_io.cpp cli/cmd_calibrate.cpp cli/calib_options.cpp cli/cmd_mesh.cpp cli/cmd_energy.cpp cli/cmd_study.cpp
               cli/version.cpp cli/checked_options.cpp cli/outputs.cpp cli/inside_run.cpp cli/firmware_views.cpp cli/cmd_memory.cpp)
target_include_directories(lensvp_main PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_main PRIVATE lensvp_boards lensvp_calib lensvp_resampler_core lensvp_dram CLI11::CLI11
                      nlohmann_json::nlohmann_json)
target_compile_definitions(lensvp_main PRIVATE LENSVP_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
set_target_properties(lensvp_main PROPERTIES OUTPUT_NAME lensvp-main RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})

# lensvp --version: the project's version and the git revision, looked up at every build.
set(LENSVP_GIT_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/lensvp_git_revision.h)
add_custom_target(lensvp_git_revision
                  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${LENSVP_GIT_HEADER}
                          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/version.cmake
                  BYPRODUCTS ${LENSVP_GIT_HEADER} COMMENT "" VERBATIM)
add_dependencies(lensvp_main lensvp_git_revision)
target_include_directories(lensvp_main PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
target_compile_definitions(lensvp_main PRIVATE LENSVP_VERSION="${PROJECT_VERSION}")
target_link_libraries(lensvp_main PRIVATE Eigen3::Eigen)

# `--firmware` without a file boots the rv32 image this build makes.
target_compile_definitions(lensvp_main PRIVATE LENSVP_DEFAULT_FW_ELF="${LENSVP_FW_ELF}")
if(TARGET firmware_rv32)
  add_dependencies(lensvp_main firmware_rv32)
endif()

# `lensvp`: answers --help, CMD --help and --version from texts recorded from lensvp-main at
# build time, and runs lensvp-main for everything else (cli/launcher.cpp says why).
set(LENSVP_HELP_HEADER ${CMAKE_CURRENT_BINARY_DIR}/generated/lensvp_help_texts.h)
add_custom_command(OUTPUT ${LENSVP_HELP_HEADER}
                   COMMAND ${CMAKE_COMMAND} -E env ASAN_OPTIONS=detect_leaks=0
                           ${CMAKE_COMMAND} -DMAIN=$<TARGET_FILE:lensvp_main> -DOUT=${LENSVP_HELP_HEADER}
                           -DCOMMANDS=lut,correct,run,params,calibrate,mesh,energy,memory
                           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/help_texts.cmake
                   DEPENDS lensvp_main ${CMAKE_CURRENT_SOURCE_DIR}/cli/help_texts.cmake
                   COMMENT "Recording lensvp-main's help texts" VERBATIM)
add_executable(lensvp cli/launcher.cpp ${LENSVP_HELP_HEADER})
target_include_directories(lensvp PRIVATE ${CMAKE_CURRENT_BINARY_DIR}/generated)
set_target_properties(lensvp PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_dependencies(lensvp lensvp_main)
