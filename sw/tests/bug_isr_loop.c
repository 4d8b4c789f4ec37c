/* Planted bug: the vsync handler hands each frame to main and waits, spinning, until main has
 * taken it - but main runs only when the handler returns (interrupts do not nest), so the
 * first vsync's handler spins for ever inside the trap.  Expected: exit 7 with --fail-on-hang,
 * at a pc in lensvp_test_isr, inside the machine external interrupt handler; fixed, it passes
 * after 3 vsyncs. */
#include "lensvp_hal.h"
#include "lensvp_regs.h"
#include "lensvp_test.h"

#define MIE_MEIE    (UINT32_C(1) << 11)
#define MSTATUS_MIE UINT32_C(0x8)

static volatile int frame_ready;

void lensvp_test_isr(void) {
  const uint32_t pending = hal_read32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_STATUS);
  hal_write32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_STATUS, pending); /* acknowledged (W1C) */
  if (pending & LENSVP_IRQ_VSYNC) {
    frame_ready = 1;
    while (frame_ready) {
    } /* the bug: main clears it, but main cannot run until this returns */
  }
}

int main(void) {
  hal_write32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_MASK, LENSVP_IRQ_VSYNC);
  __asm__ volatile("csrs mie, %0" : : "r"(MIE_MEIE));
  __asm__ volatile("csrs mstatus, %0" : : "r"(MSTATUS_MIE));
  for (unsigned taken = 0; taken < 3;) {
    if (frame_ready) {
      frame_ready = 0;
      ++taken;
    } else {
      hal_wait_for_interrupt();
    }
  }
  return 0;
}
