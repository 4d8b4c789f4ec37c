# lensvp_add_firmware: builds a bare-metal rv32imc image for the RC100 board's core.
#
#   include(/path/to/sw/LensvpFirmware.cmake)
#   lensvp_add_firmware(NAME SOURCES src... [RUNTIME test|app] [DEFINES D[=V]...] [INCLUDES dir...])
#
# Links ${CMAKE_CURRENT_BINARY_DIR}/NAME.elf with riscv64-unknown-elf-gcc and the shipped image's
# flags, crt0, linker script, MMIO HAL and console (sw/hal/console.c), plus
#   RUNTIME test (default): sw/hal/start_test.c - main()'s return is the finisher's verdict;
#   RUNTIME app: sw/hal/start_rv32.c and the shipped firmware (sw/fw/*.c) - a variant of it
#                (SOURCES may then be empty, e.g. only DEFINES LENSVP_FW_CALIBRATED="fw.h").
# Makes the target NAME (built by ALL), sets NAME_ELF in the caller's scope and the target's
# property LENSVP_ELF to the image's path.  Without the compiler it makes nothing (NAME_ELF empty)
# and says so once.
# Needs no language enabled: a project(x NONE) can use it.

set_property(GLOBAL PROPERTY LENSVP_SW_DIR "${CMAKE_CURRENT_LIST_DIR}")

find_program(LENSVP_RV32_CC riscv64-unknown-elf-gcc)

# The shipped image's flags (sw/CMakeLists.txt builds lensvp_fw_rv32.elf with them).
set(LENSVP_RV32_FLAGS -std=c11 -Wall -Wextra -Werror -O2 -g -march=rv32imc_zicsr -mabi=ilp32 -ffreestanding -nostdlib
                      -Wl,--no-warn-rwx-segments)
# The shipped firmware's sources, in the order its image links them.
set(LENSVP_FW_APP_SOURCES fw/lensvp_lut.c fw/lensvp_params.c fw/lensvp_drv.c fw/lensvp_app.c)
# The function may be called from any directory: it reads these, not the variables.
set_property(GLOBAL PROPERTY LENSVP_RV32_FLAGS "${LENSVP_RV32_FLAGS}")
set_property(GLOBAL PROPERTY LENSVP_FW_APP_SOURCES "${LENSVP_FW_APP_SOURCES}")

function(lensvp_add_firmware name)
  cmake_parse_arguments(PARSE_ARGV 1 fw "" "RUNTIME" "SOURCES;DEFINES;INCLUDES")
  if(fw_UNPARSED_ARGUMENTS)
    message(FATAL_ERROR "lensvp_add_firmware(${name}): unknown arguments ${fw_UNPARSED_ARGUMENTS}")
  endif()
  if(NOT fw_RUNTIME)
    set(fw_RUNTIME test)
  endif()
  if(NOT fw_RUNTIME MATCHES "^(test|app)$")
    message(FATAL_ERROR "lensvp_add_firmware(${name}): RUNTIME is test or app, not ${fw_RUNTIME}")
  endif()
  if(fw_RUNTIME STREQUAL "test" AND NOT fw_SOURCES)
    message(FATAL_ERROR "lensvp_add_firmware(${name}): a test needs SOURCES (the file with main)")
  endif()
  if(NOT LENSVP_RV32_CC)
    set(${name}_ELF "" PARENT_SCOPE)
    get_property(told GLOBAL PROPERTY LENSVP_RV32_CC_MISSING_TOLD)
    if(NOT told) # once, not once per image
      message(STATUS "riscv64-unknown-elf-gcc not found: lensvp_add_firmware builds no rv32 image (${name}...)")
      set_property(GLOBAL PROPERTY LENSVP_RV32_CC_MISSING_TOLD ON)
    endif()
    return()
  endif()

  get_property(sw GLOBAL PROPERTY LENSVP_SW_DIR)
  get_property(flags GLOBAL PROPERTY LENSVP_RV32_FLAGS)
  get_property(app GLOBAL PROPERTY LENSVP_FW_APP_SOURCES)
  set(srcs ${sw}/hal/crt0_rv32.S)
  foreach(s IN LISTS fw_SOURCES)
    get_filename_component(s "${s}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND srcs "${s}")
  endforeach()
  if(fw_RUNTIME STREQUAL "test")
    list(APPEND srcs ${sw}/hal/start_test.c)
  else()
    list(TRANSFORM app PREPEND ${sw}/)
    list(APPEND srcs ${app} ${sw}/hal/start_rv32.c)
  endif()
  list(APPEND srcs ${sw}/hal/hal_mmio.c ${sw}/hal/console.c)

  set(defines)
  foreach(d IN LISTS fw_DEFINES)
    list(APPEND defines "-D${d}")
  endforeach()
  set(includes)
  file(GLOB headers ${sw}/include/*.h ${sw}/hal/*.h)
  foreach(dir IN LISTS fw_INCLUDES)
    get_filename_component(dir "${dir}" ABSOLUTE BASE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
    list(APPEND includes "-I${dir}")
    file(GLOB more ${dir}/*.h)
    list(APPEND headers ${more})
  endforeach()

  set(elf ${CMAKE_CURRENT_BINARY_DIR}/${name}.elf)
  set(ld ${sw}/hal/lensvp_rv32.ld)
  add_custom_command(OUTPUT ${elf}
    COMMAND ${LENSVP_RV32_CC} ${flags} ${defines} ${includes} -I${sw}/include -T ${ld} ${srcs} -o ${elf}
    DEPENDS ${srcs} ${ld} ${headers}
    COMMENT "Firmware ${name}.elf for the rv32imc core (RUNTIME ${fw_RUNTIME})" VERBATIM)
  add_custom_target(${name} ALL DEPENDS ${elf})
  set_target_properties(${name} PROPERTIES LENSVP_ELF ${elf})
  set(${name}_ELF ${elf} PARENT_SCOPE)
endfunction()
