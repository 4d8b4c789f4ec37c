# Firmware (C11, freestanding, integer only).  Built twice: for the host, linked into the
# virtual platform (the CPU model supplies the HAL), and - when Debian's
# gcc-riscv64-unknown-elf is installed - for a bare-metal rv32imc target (compile + link
# check with volatile-MMIO HAL, no libc, no libgcc).
set(LENSVP_FW_SOURCES fw/lensvp_lut.c fw/lensvp_params.c fw/lensvp_drv.c fw/lensvp_app.c)
list(TRANSFORM LENSVP_FW_SOURCES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE LENSVP_FW_PATHS)

add_library(lensvp_fw STATIC ${LENSVP_FW_SOURCES})
target_include_directories(lensvp_fw PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
set_target_properties(lensvp_fw PROPERTIES C_STANDARD 11 C_STANDARD_REQUIRED ON C_EXTENSIONS OFF)
target_compile_options(lensvp_fw PRIVATE -ffreestanding -Werror)

find_program(LENSVP_RV32_CC riscv64-unknown-elf-gcc)
if(LENSVP_RV32_CC)
  set(rv32_elf ${CMAKE_CURRENT_BINARY_DIR}/lensvp_fw_rv32.elf)
  set(rv32_flags -std=c11 -Wall -Wextra -Werror -O2 -march=rv32imc -mabi=ilp32 -ffreestanding -nostdlib
                 -I${CMAKE_CURRENT_SOURCE_DIR}/include)
  set(rv32_srcs ${LENSVP_FW_PATHS} ${CMAKE_CURRENT_SOURCE_DIR}/hal/hal_mmio.c ${CMAKE_CURRENT_SOURCE_DIR}/hal/start_rv32.c)
  add_custom_command(OUTPUT ${rv32_elf}
    COMMAND ${LENSVP_RV32_CC} ${rv32_flags} -Wl,-e,lensvp_start -Wl,-Ttext=0x0 ${rv32_srcs} -o ${rv32_elf}
    DEPENDS ${rv32_srcs} ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_regs.h ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_fw.h
            ${CMAKE_CURRENT_SOURCE_DIR}/include/lensvp_hal.h
    COMMENT "Firmware for bare-metal rv32imc (target-clean check)" VERBATIM)
  add_custom_target(firmware_rv32 ALL DEPENDS ${rv32_elf})
  add_test(NAME FirmwareRv32.CompilesBareMetal
           COMMAND ${LENSVP_RV32_CC} ${rv32_flags} -Wl,-e,lensvp_start -Wl,-Ttext=0x0 ${rv32_srcs}
                   -o ${CMAKE_CURRENT_BINARY_DIR}/lensvp_fw_rv32_test.elf)
else()
  message(STATUS "riscv64-unknown-elf-gcc not found: the rv32 firmware check is skipped (scripts/deps installs it)")
endif()
