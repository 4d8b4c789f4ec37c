# Tests read and write image files with OpenCV directly (the lensvp binary loads imgcodecs/videoio lazily, models/media).
link_libraries(opencv_imgcodecs opencv_videoio)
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
# (an object library: libsystemc's main() needs sc_main linked in, not left in an archive)
add_library(sc_gtest_main OBJECT support/sc_gtest_main.cpp)
target_link_libraries(sc_gtest_main PUBLIC GTest::gtest PkgConfig::SYSTEMC)
# PARAM_NAMES: parameterised tests are named by their parameter's name only (no value suffix).
function(lensvp_add_sc_test name)
  cmake_parse_arguments(T "PARAM_NAMES" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE sc_gtest_main ${T_LIBS})
  if(T_PARAM_NAMES)
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES)
  else()
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

# Video clips (MJPG and XVID, PAL and VGA, a corrupt and a truncated one, one of empty frames) for the video-input
# tests and scripts/bench-video: build/tests/make_clips DIR [FRAMES].
add_executable(make_clips support/make_clips.cpp)
target_link_libraries(make_clips PRIVATE lensvp_core)
# A video as --input, decoded ahead on a worker thread: every clip on both boards gives the
# displayed frames of a run that decodes in the simulation thread; SIGINT and short runs.
add_test(NAME cli.video_clips COMMAND make_clips ${CMAKE_CURRENT_BINARY_DIR}/video_clips 48)
set_tests_properties(cli.video_clips PROPERTIES FIXTURES_SETUP video_clips)
foreach(t mjpg_pal mjpg_vga xvid_pal xvid_vga mjpg_pal_corrupt xvid_pal_truncated blank stop)
  add_test(NAME cli.video_input.${t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/video_input_test.py
           $<TARGET_FILE:lensvp> ${CMAKE_CURRENT_BINARY_DIR}/video_clips ${CMAKE_CURRENT_BINARY_DIR}/video_input_${t} ${t})
  set_tests_properties(cli.video_input.${t} PROPERTIES FIXTURES_REQUIRED video_clips TIMEOUT 900)
endforeach()

# Outputs written whole or not at all, bounded readers (models/fileio).
add_executable(fileio_tests fileio/fileio_test.cpp)
target_link_libraries(fileio_tests PRIVATE lensvp_fileio GTest::gtest GTest::gtest_main)
gtest_discover_tests(fileio_tests DISCOVERY_TIMEOUT 60)

# The command-line tool, driven as a user would.
# The launcher answers help and version as lensvp-main would, and passes the rest through.
add_test(NAME cli.launcher COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/cli/launcher_test.py $<TARGET_FILE:lensvp>)
add_test(NAME cli.smoke COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/cli_test.cmake)

if(LENSVP_BENCHMARKS)
  add_subdirectory(bench)
endif()

# SystemC models: block RAM (+ its geometry), router, control registers.
lensvp_add_sc_test(block_ram_tests SOURCES models/block_ram/block_ram_test.cpp models/block_ram/bram_geometry_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(router_tests SOURCES models/router/router_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(control_regs_tests SOURCES models/control_regs/control_regs_test.cpp LIBS lensvp_models)

# Whole-board runs of the RC100 platform (each test its own process).
lensvp_add_sc_test(rc100_tests SOURCES platform/rc100_test.cpp LIBS lensvp_rc100)
lensvp_add_sc_test(fw_cpu_tests SOURCES platform/fw_cpu_test.cpp LIBS lensvp_rc100)
lensvp_add_sc_test(checked_board_tests SOURCES platform/checked_board_test.cpp LIBS lensvp_rc100 lensvp_hd720)
# The display path (lock-step or output FIFO) of both boards against whole-board runs, each
# point simulated in a child process.
lensvp_add_sc_test(display_path_tests SOURCES platform/display_path_test.cpp LIBS lensvp_rc100 lensvp_hd720)
# Temporal decoupling: the same displayed frames at every global quantum (child processes).
lensvp_add_sc_test(quantum_tests SOURCES platform/quantum_test.cpp LIBS lensvp_rc100 lensvp_hd720)
# --diagram's walk of the elaborated boards.
lensvp_add_sc_test(diagram_tests SOURCES platform/diagram_test.cpp LIBS lensvp_rc100 lensvp_hd720)
target_compile_definitions(diagram_tests PRIVATE LENSVP_FW_ELF="${LENSVP_FW_ELF}")
if(TARGET firmware_rv32)
  add_dependencies(diagram_tests firmware_rv32)
endif()
# The reference documents against the program and the register header.
add_test(NAME docs.cli_reference COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_test.py cli_reference
         $<TARGET_FILE:lensvp> ${PROJECT_SOURCE_DIR}/platform/cli/README.md)
add_test(NAME docs.register_map COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_test.py register_map
         ${PROJECT_SOURCE_DIR}/sw/include/lensvp_regs.h ${PROJECT_SOURCE_DIR}/sw/README.md
         ${PROJECT_SOURCE_DIR}/models/control_regs/README.md)
# Each board's parameter table in its README is what the board declares, row for row.
foreach(board rc100 hd720)
  add_test(NAME docs.param_table.${board} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_test.py param_table
           $<TARGET_FILE:lensvp> ${board} ${PROJECT_SOURCE_DIR}/platform/${board}/README.md)
  # Its sample summary is what the default run prints, figure for figure (they had gone stale).
  add_test(NAME docs.sample_summary.${board} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/docs/docs_test.py
           sample_summary $<TARGET_FILE:lensvp> ${PROJECT_SOURCE_DIR}/platform/${board}/README.md)
endforeach()
# The diagrams README shows are the boards as elaborated today (scripts/figures remakes them).
add_test(NAME cli.diagram COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_diagram
         -DSRC=${PROJECT_SOURCE_DIR} -DFW_ELF=${LENSVP_FW_ELF} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/diagram_cli_test.cmake)

# Shared test support (tests/support/*.h: the stimulus initiator) for every SystemC test.
target_include_directories(sc_gtest_main PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})

# SystemC models of the video path: frame store, PAL decoder, VGA DAC, distortion pipeline,
# interpolation unit.
lensvp_add_sc_test(frame_store_tests SOURCES models/frame_store/frame_store_test.cpp
  models/frame_store/dram_banks_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(video_decoder_tests SOURCES models/video_decoder/video_decoder_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(vga_dac_tests SOURCES models/vga_dac/vga_dac_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(distortion_pipeline_tests SOURCES models/distortion_pipeline/distortion_pipeline_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(interp_cache_tests SOURCES models/interp_cache/interp_cache_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(output_fifo_tests SOURCES models/output_fifo/output_fifo_test.cpp LIBS lensvp_models)

# Firmware (sw/): its integer arithmetic against the core, and whole simulations of the
# firmware on the RC100 CPU model.  Suites are named Firmware*: ctest -R Firmware.
add_executable(firmware_unit_tests firmware/firmware_unit_test.cpp)
target_link_libraries(firmware_unit_tests PRIVATE lensvp_core lensvp_fw GTest::gtest GTest::gtest_main)
gtest_discover_tests(firmware_unit_tests DISCOVERY_TIMEOUT 60)
lensvp_add_sc_test(firmware_tests PARAM_NAMES SOURCES firmware/firmware_platform_test.cpp LIBS lensvp_rc100)
target_compile_definitions(firmware_tests PRIVATE LENSVP_FW_ELF="${LENSVP_FW_ELF}")
if(TARGET firmware_rv32)
  add_dependencies(firmware_tests firmware_rv32)
  add_test(NAME FirmwareModes.SameBusTraceAndFramesForBootKeysAndFaults
           COMMAND ${CMAKE_COMMAND} -DFW_TESTS=$<TARGET_FILE:firmware_tests> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/firmware_modes
           -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/modes_test.cmake)
endif()
add_test(NAME cli.run_report COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_run_report
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/run_report_test.cmake)
add_test(NAME FirmwareCli.RunWithKeysTraceAndStats
         COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/firmware_cli
                 -DRV32_CC=${LENSVP_RV32_CC}
         -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/firmware_cli_test.cmake)

# Calibration (models/calib): chessboards, straightness, the fit of k, OpenCV camera files.
add_executable(calib_tests calib/calib_test.cpp)
target_link_libraries(calib_tests PRIVATE lensvp_calib lensvp_fw GTest::gtest GTest::gtest_main)
gtest_discover_tests(calib_tests DISCOVERY_TIMEOUT 60)
add_executable(make_calib_images calib/make_calib_images.cpp)
target_link_libraries(make_calib_images PRIVATE lensvp_calib)
add_test(NAME cli.calibrate COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DMAKE_IMAGES=$<TARGET_FILE:make_calib_images>
         -DCC=${CMAKE_C_COMPILER} -DSW_INCLUDE=${CMAKE_SOURCE_DIR}/sw/include -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_calibrate
         -DRV32_CC=${LENSVP_RV32_CC} -DSW_DIR=${CMAKE_SOURCE_DIR}/sw
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/calibrate_test.cmake)

# The fine resampler core (plain C++): mesh, FIR bank, resampler, spectral measure.
add_executable(resampler_core_tests
  resampler_core/mesh_test.cpp
  resampler_core/fir_bank_test.cpp
  resampler_core/fine_resampler_test.cpp
  resampler_core/fine_resampler_simd_test.cpp
  resampler_core/spectral_test.cpp)
target_link_libraries(resampler_core_tests PRIVATE lensvp_resampler_core GTest::gtest GTest::gtest_main)
gtest_discover_tests(resampler_core_tests DISCOVERY_TIMEOUT 60)
add_test(NAME cli.resampler COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_resampler
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/resampler_cli_test.cmake)

# The hd720 board: its models (720p source and sink, line buffer, resampling unit) and whole-board runs.
lensvp_add_sc_test(hd_source_tests SOURCES models/hd_source/hd_source_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(hd_sink_tests SOURCES models/hd_sink/hd_sink_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(line_buffer_tests SOURCES models/line_buffer/line_buffer_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(resampling_unit_tests SOURCES models/resampling_unit/resampling_unit_test.cpp LIBS lensvp_resampling_unit)
lensvp_add_sc_test(hd720_tests SOURCES platform/hd720_test.cpp LIBS lensvp_hd720)
add_test(NAME cli.display_path COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_display_path
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/display_path_cli_test.cmake)
add_test(NAME cli.hd720 COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_hd720
         -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/hd720_cli_test.cmake)

# Studies (scripts/study/: lensvp sweep on Snakemake, lensvp report): study files refused with
# one line, a small sweep (CSV, per-point JSON, skipped re-runs, failed points, --force), the
# minimum-clock search against required_clock_mhz, the Slurm profile as far as a dry run, the
# shipped papers.yaml against the papers' claims, the report's plots, parameters by their paths as axes,
# the general search over any numeric parameter (the shipped smallest_hd720.yaml: hd720's smallest
# 720p50 FIFO is the model's 378), and lensvp_study.py (a sweep as a pandas DataFrame, one point run).
foreach(t errors sweep search cluster papers report param_axes memory rc100_on_dram param_search notebook)
  add_test(NAME study.${t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study/study_test.py
           $<TARGET_FILE:lensvp> ${CMAKE_CURRENT_BINARY_DIR}/study_${t} ${t})
endforeach()
# The report's views (scripts/study/report.py, plots.py): a study's plots: and pareto:, the page
# self-contained, constant series as sentences, the non-dominated designs, views inside the runs, --png.
add_test(NAME study.report_views COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/study/report_test.py
         $<TARGET_FILE:lensvp> ${CMAKE_CURRENT_BINARY_DIR}/study_report_views)

# The RV32IMC core (models/rv32_cpu): the hart alone (plain C++), then the SystemC CPU on a bus.
add_executable(rv32_core_tests models/rv32_cpu/rv32_core_test.cpp)
target_link_libraries(rv32_core_tests PRIVATE lensvp_rv32 GTest::gtest GTest::gtest_main)
gtest_discover_tests(rv32_core_tests DISCOVERY_TIMEOUT 60)
add_executable(elf_image_tests models/rv32_cpu/elf_image_test.cpp)
target_link_libraries(elf_image_tests PRIVATE lensvp_rv32 GTest::gtest GTest::gtest_main)
target_compile_definitions(elf_image_tests PRIVATE LENSVP_FW_ELF="${LENSVP_FW_ELF}")
if(TARGET firmware_rv32)
  add_dependencies(elf_image_tests firmware_rv32)
endif()
gtest_discover_tests(elf_image_tests DISCOVERY_TIMEOUT 60)
lensvp_add_sc_test(rv32_cpu_tests SOURCES models/rv32_cpu/rv32_cpu_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(uart_tests SOURCES models/uart/uart_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(test_finisher_tests SOURCES models/test_finisher/test_finisher_test.cpp LIBS lensvp_models)
lensvp_add_sc_test(watchdog_tests SOURCES models/watchdog/watchdog_test.cpp LIBS lensvp_models)

find_program(LENSVP_GDB gdb-multiarch)
# Firmware tests (sw/tests/): each image runs on the board with every --fail-on-* and
# --require-verdict; the verdict is the firmware's own (exit 0 / 3), or the platform's
# diagnosis of a planted bug (exit 4..8 and its one line).
#   lensvp_add_fw_test(NAME STATUS LINE-REGEX CONSOLE-REGEX [run options...])
function(lensvp_add_fw_test name status line console)
  add_test(NAME fwtest.${name}
           COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fwtest_${name}
                   -DELF=$<TARGET_PROPERTY:${name},LENSVP_ELF> -DSTATUS=${status} "-DLINE=${line}" "-DCONSOLE=${console}"
                   "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/fw_verdict_test.cmake)
endfunction()
get_property(fw_tests GLOBAL PROPERTY LENSVP_FW_TESTS)
if(fw_tests)
  set(pc "pc 0x[0-9a-f]+")
  lensvp_add_fw_test(hello 0 "" "console\\| number -42, unsigned 3000000000, hex 0x4c565031, string \"LVP1\", char 'k'")
  lensvp_add_fw_test(uart_echo 0 "" "console\\| echo: lens" --console-in ${CMAKE_CURRENT_SOURCE_DIR}/firmware/uart_echo_input.txt)
  lensvp_add_fw_test(regs_smoke 0 "" "")
  lensvp_add_fw_test(watchdog_kick 0 "" "console\\| watchdog kicked 30 times")
  lensvp_add_fw_test(fails 3 "firmware FAIL with code 7 from ${pc} \\(" "console\\| fails: failing on purpose with code 7")
  lensvp_add_fw_test(bug_store_unmapped 4
                     "firmware trap: store access fault at ${pc} \\(main\\+0x[0-9a-f]+(, ra [a-z_]+\\+0x[0-9a-f]+)?\\), mcause 7, mtval 0x4010000c - the exception handler stopped the firmware" "")
  lensvp_add_fw_test(bug_misaligned_load 4 "firmware trap: load address misaligned at ${pc} \\(main\\+0x[0-9a-f]+(, ra [a-z_]+\\+0x[0-9a-f]+)?\\), mcause 4" "")
  lensvp_add_fw_test(bug_illegal_insn 4 "firmware trap: illegal instruction at ${pc} \\(main\\+0x[0-9a-f]+(, ra [a-z_]+\\+0x[0-9a-f]+)?\\), mcause 2" "")
  lensvp_add_fw_test(bug_enable_before_lut 5
                     "hardware error: STATUS.ERR_NO_LUT set after 0 output frames .*; the last CTRL write was at ${pc} \\(hal_write32\\+0x0, ra main\\+" "")
  lensvp_add_fw_test(bug_irq_not_acked 7
                     "firmware hang: the core has not slept \\(wfi\\) for 100.0 ms - at ${pc} .*in the machine external interrupt handler; [0-9]+ interrupts taken meanwhile \\(an interrupt storm" "")
  lensvp_add_fw_test(bug_isr_loop 7
                     "firmware hang: .* at ${pc} \\(lensvp_test_isr\\+0x[0-9a-f]+\\), in the machine external interrupt handler; 1 interrupt taken" "")
  lensvp_add_fw_test(bug_wdt_stuck 8 "watchdog expired: not kicked for 5000 us \\(TIMEOUT\\) - the core at ${pc} \\(hal_read32\\+0x0, ra wait_running\\+" "")
  lensvp_add_fw_test(bug_stack_overflow 4
                     "firmware trap: store access fault at ${pc} \\(walk\\+0x[0-9a-f]+(, ra [a-z_]+\\+0x[0-9a-f]+)?\\), mcause 7, mtval 0x[0-9a-f]+ \\(a stack overflow: 0x[0-9a-f]+ is in the stack guard .* below the stack\\) - its handler faulted too" "")
  if(LENSVP_GDB)
    add_test(NAME FirmwareGdb.FaultStopWatchpointBacktraceAndMonitor
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/gdb_fault_watch_test.sh $<TARGET_FILE:lensvp> ${LENSVP_FW_ELF}
                     $<TARGET_PROPERTY:bug_store_unmapped,LENSVP_ELF> ${CMAKE_CURRENT_BINARY_DIR}/firmware_gdb_fault)
    set_tests_properties(FirmwareGdb.FaultStopWatchpointBacktraceAndMonitor PROPERTIES TIMEOUT 300)
  endif()
  add_test(NAME FirmwareTrace.ItraceAndCoverageOfTheBoot
           COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/firmware/itrace_coverage_test.py $<TARGET_FILE:lensvp>
                   ${LENSVP_FW_ELF} ${CMAKE_CURRENT_BINARY_DIR}/firmware_itrace)
  add_test(NAME FirmwareCli.ConsoleAndFailOnOptions
           COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/fw_options
                   -DHELLO=$<TARGET_PROPERTY:hello,LENSVP_ELF> -DSTORE_BUG=$<TARGET_PROPERTY:bug_store_unmapped,LENSVP_ELF>
                   -P ${CMAKE_CURRENT_SOURCE_DIR}/firmware/fw_options_test.cmake)
endif()

# The GDB stub driven by gdb-multiarch (when both it and the rv32 image are there).
find_program(LENSVP_GDB gdb-multiarch)
if(LENSVP_GDB AND LENSVP_FW_ELF)
  add_test(NAME FirmwareGdb.BreakInspectStepAndContinueToTheEnd
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/firmware/gdb_test.sh $<TARGET_FILE:lensvp> ${LENSVP_FW_ELF}
                   ${CMAKE_CURRENT_BINARY_DIR}/firmware_gdb)
  set_tests_properties(FirmwareGdb.BreakInspectStepAndContinueToTheEnd PROPERTIES TIMEOUT 300)
else()
  message(STATUS "gdb-multiarch or the rv32 image missing: FirmwareGdb is skipped (scripts/deps installs gdb-multiarch)")
endif()

# The hart against Unicorn 2 (libunicorn-dev) on random straight-line rv32imc code.
pkg_check_modules(UNICORN IMPORTED_TARGET unicorn)
if(UNICORN_FOUND)
  add_executable(rv32_unicorn_tests models/rv32_cpu/rv32_unicorn_diff_test.cpp)
  target_link_libraries(rv32_unicorn_tests PRIVATE lensvp_rv32 PkgConfig::UNICORN GTest::gtest GTest::gtest_main)
  gtest_discover_tests(rv32_unicorn_tests DISCOVERY_TIMEOUT 60)
else()
  message(STATUS "libunicorn-dev not found: the rv32 differential test is skipped (scripts/deps installs it)")
endif()
add_executable(gdb_stub_tests models/rv32_cpu/gdb_stub_test.cpp)
target_link_libraries(gdb_stub_tests PRIVATE lensvp_rv32 GTest::gtest GTest::gtest_main)
target_include_directories(gdb_stub_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})  # support/fake_hart.h
gtest_discover_tests(gdb_stub_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 60)

# The TLM-2.0 base-protocol checker (models/tlm_check): each rule reported exactly when broken,
# and every target of both boards keeping every rule (through a checker, hand-built payloads).
lensvp_add_sc_test(tlm_check_tests SOURCES models/tlm_check/tlm_checker_test.cpp models/tlm_check/target_protocol_test.cpp
                   LIBS lensvp_models)
if(LENSVP_SANITIZE)
  target_compile_definitions(tlm_check_tests PRIVATE LENSVP_SANITIZED=1)  # a test UBSan cannot run
endif()
# Issue #13: outputs never lost or half-written, bad input in one line, signals.
# Not cli.robustness_outputs in the sanitized build: its write errors are raised after the
# simulation, and an exception thrown on the main stack once SystemC's coroutines have run
# makes ASan misread the stack (google/sanitizers#189: "ASan is ignoring requested
# __asan_handle_no_return", then a false stack-buffer-overflow); the release and checked
# builds run it.
set(robustness_parts input signal)
if(NOT LENSVP_SANITIZE)
  list(APPEND robustness_parts outputs)
endif()
foreach(part ${robustness_parts})
  add_test(NAME cli.robustness_${part} COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp>
           -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_robustness_${part}
           -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/robustness_${part}_test.cmake)
endforeach()
# Issue #28's whole case set (78 hostile inputs, files and signals, by finding: high, medium,
# low), replayed against this build: tests/robustness/hostile_cases.py, which also runs against
# any other build (--lensvp, --root) to count what held before.  Not sanitized: its children
# run under an address-space limit that ASan's shadow memory cannot live in.
if(NOT LENSVP_SANITIZE AND TARGET firmware_rv32)
  add_test(NAME robustness.hostile_cases COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/robustness/hostile_cases.py
           --lensvp $<TARGET_FILE:lensvp> --root ${PROJECT_SOURCE_DIR} --elf ${PROJECT_BINARY_DIR}/sw/lensvp_fw_rv32.elf)
  set_tests_properties(robustness.hostile_cases PROPERTIES TIMEOUT 900)
endif()
# The study-file reader's fuzz findings, replayed (scripts/fuzz also fuzzes it anew).
add_test(NAME fuzz.study_regressions COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz_study.py --seconds 0
         ${CMAKE_SOURCE_DIR}/scripts/studies/papers.yaml ${CMAKE_SOURCE_DIR}/scripts/studies/clock_vs_k.yaml
         ${CMAKE_SOURCE_DIR}/scripts/studies/smallest_hd720.yaml ${CMAKE_SOURCE_DIR}/scripts/studies/fifo_tradeoff.yaml
         ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/study/not_utf8.yaml
         ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/study/control_character.yaml
         ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/regressions/study/platform_mapping.yaml)
# (the study reader asks this build's lensvp for the boards' parameters)
set_tests_properties(fuzz.study_regressions PROPERTIES ENVIRONMENT LENSVP=$<TARGET_FILE:lensvp>)
# Views inside a run (README "Inside a run"): the series against the PNGs and the stats, the
# timeline's event counts, quality against the float reference, the bounds and bad options.
foreach(t slack counts quality hd720 errors vcd vcd_fifo dram_series energy sweep)
  add_test(NAME inside_run.${t} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/run_trace/inside_run_test.py
           $<TARGET_FILE:lensvp> ${CMAKE_CURRENT_BINARY_DIR}/inside_run_${t} ${t})
endforeach()

# Displayed frames bit for bit as recorded (tests/golden/checksums.json): one entry a run.
execute_process(COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_test.py - --list
                OUTPUT_VARIABLE golden_cases OUTPUT_STRIP_TRAILING_WHITESPACE)
string(REPLACE "\n" ";" golden_cases "${golden_cases}")
foreach(c IN LISTS golden_cases)
  add_test(NAME golden.${c} COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_test.py
           $<TARGET_FILE:lensvp> ${c})
endforeach()
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/golden/golden_test.py)

# The parameter layer, board files and the board registry (plain C++ and the boards' trees).
lensvp_add_sc_test(board_params_tests SOURCES board/params_test.cpp LIBS lensvp_boards)
add_test(NAME cli.board_params COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/cli_board_params
         -DFW_ELF=${LENSVP_FW_ELF} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/board_params_cli_test.cmake)
# One raster-timing type for every VESA / CTA-861 timing (models/common/raster_timing.h).
lensvp_add_sc_test(raster_timing_tests SOURCES models/common/raster_timing_test.cpp LIBS lensvp_models)
# External DRAM (models/dram): the core against the timing parameters (dram_core_test), the
# TLM controller (dram_controller_test, each test its own process) and `lensvp memory` as a
# user drives it.  Named dram.* and memory.*: ctest -R 'dram|memory'.
foreach(t core controller)
  add_executable(dram_${t}_tests models/dram/dram_${t}_test.cpp)
  target_link_libraries(dram_${t}_tests PRIVATE sc_gtest_main lensvp_dram)
  gtest_discover_tests(dram_${t}_tests TEST_PREFIX "dram." DISCOVERY_TIMEOUT 60)
endforeach()
add_test(NAME memory.cli COMMAND ${CMAKE_COMMAND} -DLENSVP=$<TARGET_FILE:lensvp> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/memory_cli
         -P ${CMAKE_CURRENT_SOURCE_DIR}/models/dram/memory_cli_test.cmake)
