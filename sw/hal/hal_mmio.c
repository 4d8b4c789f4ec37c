/* The HAL on the bare-metal target: volatile MMIO and wfi. */
#include "lensvp_hal.h"

void hal_write32(uint32_t addr, uint32_t value) { *(volatile uint32_t *)(uintptr_t)addr = value; }

uint32_t hal_read32(uint32_t addr) { return *(volatile uint32_t *)(uintptr_t)addr; }

void hal_wait_for_interrupt(void) {
#if defined(__riscv)
  __asm__ volatile("wfi");
#endif
}
