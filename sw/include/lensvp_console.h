/* lensvp_console.h - the firmware's console: the board's UART (lensvp_board.h), polled.
 *
 * printf, vprintf, puts and putchar below are the firmware's own (sw/hal/console.c), not a
 * libc's: the image links no libc.  They have the standard signatures, so code that calls
 * them - and GCC, which may turn printf("x\n") into puts("x") - finds them.  printf supports
 * %d %i %u %x %X %p %s %c %%, a field width (digits or *), the '-' and '0' flags, a precision
 * (the maximum length of %s, the minimum digits of an integer) and the 'l' length modifier
 * (32 bits on ilp32).  No floating point, and no %lld: printing 64-bit values needs 64-bit
 * division, which is libgcc's, and the image links no libgcc.  An unsupported conversion is
 * printed as written (%lld's 64-bit argument is still consumed, so the next ones stay right).
 *
 * '\n' is sent as '\n' alone, not "\r\n": the platform's console is a file or stdout.
 */
#ifndef LENSVP_CONSOLE_H
#define LENSVP_CONSOLE_H

#include <stdarg.h>

#ifdef __cplusplus
extern "C" {
#endif

/* Waits for LSR.THRE (the transmit FIFO is empty), then writes c to THR. */
void lensvp_uart_putc(int c);
/* The next received byte, or -1 when none is ready (LSR.DR clear); never waits. */
int lensvp_uart_getc(void);
/* The next received byte; waits for it for ever. */
int lensvp_uart_getc_blocking(void);
/* Waits until everything written has left the UART (LSR.TEMT); touches the UART only when
 * something was written since the last flush. */
void lensvp_uart_flush(void);

int printf(const char *__restrict fmt, ...) __attribute__((format(printf, 1, 2)));
int vprintf(const char *__restrict fmt, va_list ap) __attribute__((format(printf, 1, 0)));
int puts(const char *s);
int putchar(int c);

#ifdef __cplusplus
}
#endif

#endif /* LENSVP_CONSOLE_H */
