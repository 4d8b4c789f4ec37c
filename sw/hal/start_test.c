/* Bare-metal entry of a firmware test (after crt0_rv32.S, in place of start_rv32.c): main(),
 * then its verdict on the test finisher.  The trap handler serves the machine external
 * interrupt with lensvp_test_isr(); an exception stops the core as the shipped firmware's
 * does, leaving the diagnosis to the platform. */
#include "lensvp_board.h"
#include "lensvp_hal.h"
#include "stop_at_exception.h"
#include "lensvp_test.h"

#define MCAUSE_INTERRUPT UINT32_C(0x80000000)
#define IRQ_M_EXTERNAL   11u
#define MSTATUS_MIE      UINT32_C(0x8)

void lensvp_start(void);
uint32_t lensvp_trap(uint32_t mcause, uint32_t mepc, uint32_t mtval);

struct lensvp_trap_record lensvp_last_trap;

__attribute__((weak)) void lensvp_test_isr(void) {}

__attribute__((noreturn)) static void finish(uint32_t verdict) {
  __asm__ volatile("csrc mstatus, %0" : : "r"(MSTATUS_MIE)); /* no handler runs after the verdict */
  lensvp_uart_flush();                                     /* the run ends at the store */
  hal_write32(LENSVP_FINISHER_BASE + LENSVP_FINISHER_REG, verdict);
  /* Only reached on a board whose finisher let the run go on: sleep for good. */
  __asm__ volatile("csrw mie, zero");
  for (;;) hal_wait_for_interrupt();
}

void lensvp_test_pass(void) { finish(LENSVP_FINISHER_PASS); }

void lensvp_test_fail(unsigned code) {
  if (code == 0u) code = 1u;
  if (code > LENSVP_FINISHER_CODE_MAX) code = LENSVP_FINISHER_CODE_MAX;
  finish(LENSVP_FINISHER_FAIL_CODE(code));
}

void lensvp_test_check_failed(const char *file, unsigned line, const char *cond) {
  printf("FAIL %s:%u: %s\n", file, line, cond);
  lensvp_test_fail(line);
}

void lensvp_start(void) {
  const int r = main();
  if (r == 0) lensvp_test_pass();
  lensvp_test_fail(r < 0 ? 1u : (unsigned)r);
}

uint32_t lensvp_trap(uint32_t mcause, uint32_t mepc, uint32_t mtval) {
  if (mcause == (MCAUSE_INTERRUPT | IRQ_M_EXTERNAL)) {
    lensvp_test_isr();
    return mepc;
  }
  /* An exception (or an interrupt the test enabled but nothing serves) is a bug, not a verdict. */
  lensvp_stop_at_exception(&lensvp_last_trap, mcause, mepc, mtval);
  return mepc;
}
