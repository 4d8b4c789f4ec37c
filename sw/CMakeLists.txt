# Firmware (C11, freestanding, integer only).  Built twice: for the host, linked into the
# virtual platform (`--firmware host`: the host CPU model supplies the HAL), and - when
# Debian's gcc-riscv64-unknown-elf is installed - as the bootable rv32imc image the platform's
# RV32 core runs (crt0, linker script, volatile-MMIO HAL, no libc, no libgcc).  Firmware tests
# and variants of the image: lensvp_add_firmware() (LensvpFirmware.cmake); the tests: sw/tests/.
include(${CMAKE_CURRENT_SOURCE_DIR}/LensvpFirmware.cmake)
set(LENSVP_FW_SOURCES ${LENSVP_FW_APP_SOURCES})
list(TRANSFORM LENSVP_FW_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE LENSVP_FW_PATHS)

add_library(lensvp_fw STATIC ${LENSVP_FW_SOURCES})
target_include_directories(lensvp_fw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(lensvp_fw PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(lensvp_fw PRIVATE -ffreestanding -Werror)

if(LENSVP_RV32_CC)
  # The bootable image: crt0 + the firmware + the MMIO HAL, linked for the board's memory map.
  set(rv32_elf ${CMAKE_CURRENT_BINARY_DIR}/lensvp_fw_rv32.elf)
  set(rv32_ld ${CMAKE_CURRENT_SOURCE_DIR}/hal/lensvp_rv32.ld)
  set(rv32_flags ${LENSVP_RV32_FLAGS} -I${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(rv32_srcs ${CMAKE_CURRENT_SOURCE_DIR}/hal/crt0_rv32.S ${LENSVP_FW_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/hal/hal_mmio.c
                ${CMAKE_CURRENT_SOURCE_DIR}/hal/start_rv32.c)
  set(LENSVP_FW_ELF ${rv32_elf} CACHE INTERNAL "the firmware image the build makes")
  add_custom_command(OUTPUT ${rv32_elf}
    COMMAND ${LENSVP_RV32_CC} ${rv32_flags} -T ${rv32_ld} ${rv32_srcs} -o ${rv32_elf}
    DEPENDS ${rv32_srcs} ${rv32_ld} ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_regs.h
            ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_fw.h ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_hal.h
            ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_boot.h ${CMAKE_CURRENT_SOURCE_DIR}/hal/stop_at_exception.h
    COMMENT "Firmware image for the rv32imc core (bare metal)" VERBATIM)
  add_custom_target(firmware_rv32 ALL DEPENDS ${rv32_elf})
  add_test(NAME FirmwareRv32.CompilesBareMetal
           COMMAND ${LENSVP_RV32_CC} ${rv32_flags} -T ${rv32_ld} ${rv32_srcs}
                   -o ${CMAKE_CURRENT_BINARY_DIR}/lensvp_fw_rv32_test.elf)
  add_subdirectory(tests) # firmware tests: main() on the test runtime, verdict on the finisher
else()
  set(LENSVP_FW_ELF "" CACHE INTERNAL "the firmware image the build makes")
  message(STATUS "riscv64-unknown-elf-gcc not found: the rv32 firmware image is not built (scripts/deps installs it)")
endif()
