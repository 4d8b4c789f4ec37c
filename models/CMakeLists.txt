# Outputs written whole or not at all, bounded text readers (plain C++).
add_library(lensvp_fileio STATIC fileio/safe_file.cpp)
target_include_directories(lensvp_fileio PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_compile_features(lensvp_fileio PUBLIC cxx_std_17)
add_subdirectory(core)

# Image and video files: liblensvp_media.so (OpenCV imgcodecs + videoio, ~220 shared libraries)
# is dlopen()ed on first use, so a process that reads and writes no files never loads them.
add_library(lensvp_media_plugin MODULE media/media_plugin.cpp)
target_include_directories(lensvp_media_plugin PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_media_plugin PRIVATE opencv_core opencv_imgcodecs opencv_videoio)
set_target_properties(lensvp_media_plugin PROPERTIES OUTPUT_NAME lensvp_media PREFIX lib
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR})
add_library(lensvp_media STATIC media/media.cpp)
target_include_directories(lensvp_media PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_media PUBLIC lensvp_fileio opencv_core ${CMAKE_DL_LIBS})
target_compile_definitions(lensvp_media PRIVATE LENSVP_MEDIA_PLUGIN_PATH="$<TARGET_FILE:lensvp_media_plugin>")
add_dependencies(lensvp_media lensvp_media_plugin)
add_subdirectory(calib)
add_subdirectory(resampler_core)

# The RV32IMC hart, its ELF reader and GDB stub (plain C++, no SystemC).
add_library(lensvp_rv32 STATIC rv32_cpu/rv32_core.cpp rv32_cpu/rv32_disasm.cpp rv32_cpu/instruction_trace.cpp
            rv32_cpu/coverage.cpp rv32_cpu/elf_image.cpp rv32_cpu/gdb_stub.cpp)
target_include_directories(lensvp_rv32 PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(lensvp_rv32 PUBLIC lensvp_fileio)

# SystemC models: one folder each, one library for the lot (they are small).
add_library(lensvp_models STATIC
  common/checksum_behind.cpp
  common/params.cpp
  common/raster_timing.cpp
  common/display_frames.cpp
  common/pixel_times.cpp
  block_ram/bram_geometry.cpp
  block_ram/block_ram.cpp
  router/router.cpp
  control_regs/control_regs.cpp
  frame_store/frame_store.cpp
  frame_store/dram_banks.cpp
  dram/dram_config.cpp
  dram/address_map.cpp
  dram/dram_stats.cpp
  dram/dram_scheduler.cpp
  video_decoder/decode_ahead.cpp
  video_decoder/frame_source.cpp
  video_decoder/video_decoder.cpp
  display_sink/display_sink.cpp
  distortion_pipeline/distortion_unit.cpp
  interp_cache/interp_unit.cpp
  interp_cache/unit_schedule.cpp
  output_fifo/fifo_timing.cpp
  output_fifo/display_path.cpp
  output_fifo/output_fifo.cpp
  hd_source/hd_source.cpp
  line_buffer/line_buffer.cpp
  rv32_cpu/rv32_cpu.cpp
  rv32_cpu/code_ram.cpp
  rv32_cpu/clint.cpp
  uart/uart16550.cpp
  uart/uart.cpp
  uart/console.cpp
  test_finisher/test_finisher.cpp
  watchdog/watchdog.cpp
  tlm_check/tlm_checker.cpp
  run_trace/series.cpp
  run_trace/frame_quality.cpp
  run_trace/trace_events.cpp
  run_trace/signal_trace.cpp)
target_include_directories(lensvp_models PUBLIC ${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/sw/include)
target_link_libraries(lensvp_models PUBLIC lensvp_core lensvp_media lensvp_rv32 PkgConfig::SYSTEMC nlohmann_json::nlohmann_json
                      Threads::Threads hwy::hwy)
# The SIMD timing loops must round as the one-at-a-time loops: no fused multiply-add on the
# targets that have it (GCC contracts a·b + c in C++ by default).
set_source_files_properties(common/pixel_times.cpp PROPERTIES COMPILE_OPTIONS -ffp-contract=off)
# Checked build: the boards bind every socket through a TlmChecker (tlm_check/bind_checked.h).
target_compile_definitions(lensvp_models PUBLIC $<$<BOOL:${LENSVP_TLM_CHECK}>:LENSVP_TLM_CHECK=1>)

# The fine-resampling unit (wraps the resampler core; used by the hd720 board).
add_library(lensvp_resampling_unit STATIC resampling_unit/resampling_unit.cpp resampling_unit/bram_budget.cpp
  resampling_unit/row_schedule.cpp)
target_link_libraries(lensvp_resampling_unit PUBLIC lensvp_models lensvp_resampler_core)

# External DRAM (models/dram): the JEDEC timing, address mapping and scheduling core (plain C++),
# the access patterns of `lensvp memory`, and the TLM-2.0 controller that wraps the core.
# (The core's sources are in lensvp_models: the frame store's DRAM kind times with it.)
add_library(lensvp_dram STATIC dram/traffic.cpp dram/dram_controller.cpp)
target_link_libraries(lensvp_dram PUBLIC lensvp_models)
