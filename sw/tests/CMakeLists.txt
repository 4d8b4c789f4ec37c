# Firmware tests: each a main() on the test runtime (sw/hal/start_test.c), its verdict on the
# board's test finisher.  What each checks or plants and what a run gives: sw/README.md.
set(tests hello uart_echo regs_smoke fails
          watchdog_kick bug_store_unmapped bug_misaligned_load bug_illegal_insn bug_stack_overflow bug_irq_not_acked
          bug_isr_loop bug_wdt_stuck)
foreach(t IN LISTS tests)
  lensvp_add_firmware(${t} SOURCES ${t}.c)
endforeach()
# Through the shipped driver: the wrong order is the driver's own calls in the wrong order.
lensvp_add_firmware(bug_enable_before_lut SOURCES bug_enable_before_lut.c ../fw/lensvp_lut.c ../fw/lensvp_params.c
                                                  ../fw/lensvp_drv.c)
# For the ctest entries (tests/): the names; each image is $<TARGET_PROPERTY:name,LENSVP_ELF>.
set_property(GLOBAL PROPERTY LENSVP_FW_TESTS ${tests} bug_enable_before_lut)
