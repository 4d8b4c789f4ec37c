/* lensvp_board.h - the RC100 board's memory map as the RV32 core sees it, and the registers of
 * its firmware-test devices (test finisher, watchdog, UART).
 *
 * Constants only, no code: the firmware (C11, rv32) and the platform (C++) both include it.
 * The correction hardware's own registers are in lensvp_regs.h (included here, not copied).
 */
#ifndef LENSVP_BOARD_H
#define LENSVP_BOARD_H

#include <stdint.h>

#include "lensvp_regs.h"

/* ---- Address map ------------------------------------------------------------------- */
#define LENSVP_RAM_BASE         UINT32_C(0x00000000) /* code/data RAM; reset pc is e_entry */
#define LENSVP_RAM_SIZE         UINT32_C(0x00002000) /* 8 KiB                              */
#define LENSVP_CLINT_BASE       UINT32_C(0x02000000) /* machine timer, software interrupt  */
#define LENSVP_CLINT_SIZE       UINT32_C(0x00010000) /* 64 KiB window                      */
#define LENSVP_FINISHER_BASE    UINT32_C(0x00100000) /* test finisher (sifive_test)        */
#define LENSVP_FINISHER_SIZE    UINT32_C(0x00001000) /* 4 KiB window                       */
#define LENSVP_WDT_BASE         UINT32_C(0x00110000) /* watchdog timer                     */
#define LENSVP_WDT_SIZE         UINT32_C(0x00001000) /* 4 KiB window                       */
#define LENSVP_UART_BASE        UINT32_C(0x10000000) /* 16550 subset                       */
#define LENSVP_UART_SIZE        UINT32_C(0x00000100) /* 256-byte window                    */
/* The correction hardware: LENSVP_REGS_BASE (0x40000000), LENSVP_LUT_BASE, LENSVP_CACHE_BASE. */

/* ---- CLINT (32-bit aligned accesses; mtime counts at 1 MHz) --------------------------- */
#define LENSVP_CLINT_MSIP         UINT32_C(0x0000) /* [0] MSIP                            */
#define LENSVP_CLINT_MTIMECMP     UINT32_C(0x4000) /* low word; high word at +4; reset ~0 */
#define LENSVP_CLINT_MTIME        UINT32_C(0xBFF8) /* low word; high word at +4           */
#define LENSVP_CLINT_MTIME_HZ     UINT32_C(1000000)

/* ---- Test finisher: one 32-bit store to offset 0 ends the run ------------------------
 * As QEMU's virt board (sifive_test): 0x5555 passes, (code << 16) | 0x3333 fails with a
 * 16-bit code; any other value is refused (store access fault). */
#define LENSVP_FINISHER_REG       UINT32_C(0x00)
#define LENSVP_FINISHER_PASS      UINT32_C(0x5555)
#define LENSVP_FINISHER_FAIL      UINT32_C(0x3333)
#define LENSVP_FINISHER_CODE_SHIFT 16u
#define LENSVP_FINISHER_CODE_MAX  UINT32_C(0xFFFF)
#define LENSVP_FINISHER_FAIL_CODE(code) \
  ((((uint32_t)(code) & LENSVP_FINISHER_CODE_MAX) << LENSVP_FINISHER_CODE_SHIFT) | LENSVP_FINISHER_FAIL)

/* ---- Watchdog (32-bit aligned accesses; counts mtime's 1 MHz ticks) -----------------
 * Not kicked within TIMEOUT ticks of the last kick (or of EN), it ends the run (exit 8).
 * Once EN is set only reset clears it; a KICK value other than the key is refused. */
#define LENSVP_WDT_CTRL           UINT32_C(0x0) /* RW  [0] EN (sticky)                     */
#define LENSVP_WDT_TIMEOUT        UINT32_C(0x4) /* RW  ticks a kick gives                  */
#define LENSVP_WDT_KICK           UINT32_C(0x8) /* W   LENSVP_WDT_KICK_KEY restarts it     */
#define LENSVP_WDT_REMAINING      UINT32_C(0xC) /* R   ticks left                          */
#define LENSVP_WDT_CTRL_EN        UINT32_C(0x1)
#define LENSVP_WDT_KICK_KEY       UINT32_C(0x4B49434B) /* "KICK"                           */

/* ---- UART: 16550 subset, 8-bit registers at byte offsets (reg-shift 0, byte accesses) --
 * Reset state is the boot loader's: 8N1, divisor 1 of a 1.8432 MHz clock (115200 baud),
 * FIFOs on (16 bytes).  No interrupt is wired: drivers poll LSR. */
#define LENSVP_UART_CLOCK_HZ      UINT32_C(1843200)
#define LENSVP_UART_DIVISOR       1u                 /* DLM:DLL at reset                  */
#define LENSVP_UART_BAUD          UINT32_C(115200)   /* CLOCK_HZ / (16 * DIVISOR)         */
#define LENSVP_UART_FIFO_DEPTH    16u

#define LENSVP_UART_RBR           UINT32_C(0x0) /* R   receive buffer (DLAB = 0)           */
#define LENSVP_UART_THR           UINT32_C(0x0) /* W   transmit holding (DLAB = 0)         */
#define LENSVP_UART_DLL           UINT32_C(0x0) /* RW  divisor latch low (DLAB = 1)        */
#define LENSVP_UART_IER           UINT32_C(0x1) /* RW  interrupt enable (DLAB = 0)         */
#define LENSVP_UART_DLM           UINT32_C(0x1) /* RW  divisor latch high (DLAB = 1)       */
#define LENSVP_UART_IIR           UINT32_C(0x2) /* R   interrupt identification            */
#define LENSVP_UART_FCR           UINT32_C(0x2) /* W   FIFO control                        */
#define LENSVP_UART_LCR           UINT32_C(0x3) /* RW  line control                        */
#define LENSVP_UART_MCR           UINT32_C(0x4) /* RW  modem control                       */
#define LENSVP_UART_LSR           UINT32_C(0x5) /* R   line status                         */
#define LENSVP_UART_MSR           UINT32_C(0x6) /* R   modem status                        */
#define LENSVP_UART_SCR           UINT32_C(0x7) /* RW  scratch                             */

/* LSR */
#define LENSVP_UART_LSR_DR        UINT32_C(0x01) /* bit 0: a received byte is in RBR       */
#define LENSVP_UART_LSR_OE        UINT32_C(0x02) /* bit 1: overrun                         */
#define LENSVP_UART_LSR_THRE      UINT32_C(0x20) /* bit 5: transmit holding/FIFO empty     */
#define LENSVP_UART_LSR_TEMT      UINT32_C(0x40) /* bit 6: FIFO and shift register empty   */

/* LCR */
#define LENSVP_UART_LCR_WLS_8     UINT32_C(0x03) /* bits [1:0]: 8 data bits                */
#define LENSVP_UART_LCR_STB       UINT32_C(0x04) /* bit 2: 2 stop bits (0: 1)              */
#define LENSVP_UART_LCR_PEN       UINT32_C(0x08) /* bit 3: parity enable                   */
#define LENSVP_UART_LCR_DLAB      UINT32_C(0x80) /* bit 7: offsets 0/1 are DLL/DLM         */
#define LENSVP_UART_LCR_8N1       LENSVP_UART_LCR_WLS_8

/* FCR (write only) */
#define LENSVP_UART_FCR_FIFOE     UINT32_C(0x01) /* bit 0: FIFOs enabled                   */
#define LENSVP_UART_FCR_RFIFOR    UINT32_C(0x02) /* bit 1: clear the receive FIFO          */
#define LENSVP_UART_FCR_XFIFOR    UINT32_C(0x04) /* bit 2: clear the transmit FIFO         */

#endif /* LENSVP_BOARD_H */
