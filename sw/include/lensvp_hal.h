/* lensvp_hal.h - the firmware's only way to the hardware.
 *
 * On the host (the virtual platform) these are implemented by the CPU model
 * (platform/rc100/fw_cpu.cpp): each access is a timed TLM transaction, and waiting for an
 * interrupt suspends the firmware's thread until the interrupt line rises.  On the target
 * (sw/hal/hal_mmio.c) they are volatile MMIO and `wfi`.
 */
#ifndef LENSVP_HAL_H
#define LENSVP_HAL_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

void hal_write32(uint32_t addr, uint32_t value);
uint32_t hal_read32(uint32_t addr);
/* Returns when an interrupt is pending (the line is high); the caller serves it. */
void hal_wait_for_interrupt(void);

#ifdef __cplusplus
}
#endif

#endif /* LENSVP_HAL_H */
