# libFuzzer targets (clang, -DLENSVP_FUZZ=ON; scripts/fuzz builds them in build-fuzz and runs
# each for a bounded time from its seed corpus in corpus/NAME, after the regression inputs
# in regressions/NAME).  The libraries they link are built with -fsanitize=fuzzer-no-link
# and ASan + UBSan (the top-level CMakeLists.txt).
set(fuzz_targets)
function(lensvp_fuzzer name)
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE ${ARGN})
  target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  set(fuzz_targets ${fuzz_targets} ${name} PARENT_SCOPE)
endfunction()
lensvp_fuzzer(fuzz_mesh lensvp_resampler_core)
lensvp_fuzzer(fuzz_config lensvp_calib)
lensvp_fuzzer(fuzz_camera lensvp_calib)
lensvp_fuzzer(fuzz_elf lensvp_rv32)
lensvp_fuzzer(fuzz_gdb lensvp_rv32)
target_include_directories(fuzz_gdb PRIVATE ${CMAKE_SOURCE_DIR}/tests)  # support/fake_hart.h
add_executable(fuzz_keys fuzz_keys.cpp ${CMAKE_SOURCE_DIR}/platform/rc100/key_script.cpp)
target_include_directories(fuzz_keys PRIVATE ${CMAKE_SOURCE_DIR}/platform)
target_link_libraries(fuzz_keys PRIVATE lensvp_fileio)
target_link_options(fuzz_keys PRIVATE -fsanitize=fuzzer)
add_custom_target(fuzzers DEPENDS ${fuzz_targets} fuzz_keys)
