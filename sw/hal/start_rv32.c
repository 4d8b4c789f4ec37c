/* Bare-metal entry on the rv32 target (after crt0_rv32.S): the configuration, the boot, then
 * interrupts.  The configuration is the loader's boot block when it wrote one (lensvp_boot.h),
 * else the RC100 defaults - or, in a calibrated image (-DLENSVP_FW_CALIBRATED='"fw.h"' with the
 * header written by `lensvp calibrate --fw-header fw.h`), its k, centre and normalisation.
 * The firmware then sleeps in wfi; the control registers' irq (machine external interrupt)
 * enters lensvp_trap(), which serves it with lensvp_fw_isr(). */
#include "lensvp_boot.h"
#include "lensvp_fw.h"
#include "lensvp_hal.h"
#include "stop_at_exception.h"
#ifdef LENSVP_FW_CALIBRATED
#include LENSVP_FW_CALIBRATED
#ifndef LENSVP_FW_CALIBRATED_APPLY
#error "LENSVP_FW_CALIBRATED names a header without LENSVP_FW_CALIBRATED_APPLY (write it with lensvp calibrate --fw-header)"
#endif
#endif

#define MCAUSE_INTERRUPT  UINT32_C(0x80000000)
#define IRQ_M_EXTERNAL    11u
#define MIE_MEIE          (UINT32_C(1) << IRQ_M_EXTERNAL)
#define MSTATUS_MIE       UINT32_C(0x8)

void lensvp_start(void);
uint32_t lensvp_trap(uint32_t mcause, uint32_t mepc, uint32_t mtval);

__attribute__((section(".boot_block"))) struct lensvp_boot_block lensvp_boot_block;
int lensvp_boot_result;
struct lensvp_trap_record lensvp_last_trap;

void lensvp_start(void) {
  struct lensvp_fw_config own;
  const struct lensvp_fw_config *c = &own;
  if (lensvp_boot_block.magic == LENSVP_BOOT_MAGIC) {
    c = &lensvp_boot_block.config;
  } else {
    lensvp_fw_default_config(&own);
#ifdef LENSVP_FW_CALIBRATED
    LENSVP_FW_CALIBRATED_APPLY(&own); /* k, centre, size, normalisation; the rest stay the defaults */
#endif
  }
  lensvp_boot_result = lensvp_fw_boot(c);
  __asm__ volatile("csrs mie, %0" : : "r"(MIE_MEIE));
  __asm__ volatile("csrs mstatus, %0" : : "r"(MSTATUS_MIE));
  for (;;) hal_wait_for_interrupt();
}

uint32_t lensvp_trap(uint32_t mcause, uint32_t mepc, uint32_t mtval) {
  if (mcause == (MCAUSE_INTERRUPT | IRQ_M_EXTERNAL)) {
    lensvp_fw_isr();
    return mepc;
  }
  lensvp_stop_at_exception(&lensvp_last_trap, mcause, mepc, mtval);  /* (an exception is a firmware bug) */
  return mepc;
}
