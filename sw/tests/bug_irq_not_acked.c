/* Planted bug: the vsync handler reads IRQ_STATUS as if the read acknowledged it; it is
 * write-1-to-clear, so the interrupt line stays high after the first vsync and the handler is
 * re-entered at once, for ever - an interrupt storm in which main never runs again.
 * Expected: exit 7 with --fail-on-hang (an interrupt storm: thousands of interrupts, no
 * sleep); fixed, it passes after 3 vsyncs. */
#include "lensvp_hal.h"
#include "lensvp_regs.h"
#include "lensvp_test.h"

#define MIE_MEIE    (UINT32_C(1) << 11)
#define MSTATUS_MIE UINT32_C(0x8)

static volatile uint32_t vsyncs;

void lensvp_test_isr(void) {
  const uint32_t pending = hal_read32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_STATUS); /* the bug: no write back */
  if (pending & LENSVP_IRQ_VSYNC) ++vsyncs;
}

int main(void) {
  const uint32_t frames0 = hal_read32(LENSVP_REGS_BASE + LENSVP_REG_OUT_FRAMES);
  hal_write32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_MASK, LENSVP_IRQ_VSYNC);
  __asm__ volatile("csrs mie, %0" : : "r"(MIE_MEIE));
  __asm__ volatile("csrs mstatus, %0" : : "r"(MSTATUS_MIE));
  while (vsyncs < 3) hal_wait_for_interrupt();
  /* Each vsync counted once: as many as the display produced frames. */
  LENSVP_CHECK(hal_read32(LENSVP_REGS_BASE + LENSVP_REG_OUT_FRAMES) - frames0 == vsyncs);
  return 0;
}
