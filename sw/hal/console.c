/* The console on the board's UART: polled byte I/O and the firmware's own printf, puts and
 * putchar - not a libc's (what printf supports: lensvp_console.h).  Integer only; 32-bit
 * division at most, so nothing needs libgcc. */
#include <stdint.h>

#include "lensvp_board.h"
#include "lensvp_console.h"

/* The UART's registers are bytes (reg-shift 0): a word access would reach four of them. */
static uint8_t uart_read(uint32_t reg) { return *(volatile uint8_t *)(uintptr_t)(LENSVP_UART_BASE + reg); }
static void uart_write(uint32_t reg, uint8_t v) { *(volatile uint8_t *)(uintptr_t)(LENSVP_UART_BASE + reg) = v; }

static int tx_since_flush; /* a test that never printed never touches the UART */

/* Not inlined: one copy of the poll loop serves every caller. */
__attribute__((noinline)) void lensvp_uart_putc(int c) {
  /* THRE says the FIFO is empty, not that it has room: one byte per THRE never overflows it
   * (as Linux's 8250 console writes). */
  while (!(uart_read(LENSVP_UART_LSR) & LENSVP_UART_LSR_THRE)) {
  }
  uart_write(LENSVP_UART_THR, (uint8_t)c);
  tx_since_flush = 1;
}

int lensvp_uart_getc(void) {
  if (!(uart_read(LENSVP_UART_LSR) & LENSVP_UART_LSR_DR)) return -1;
  return uart_read(LENSVP_UART_RBR);
}

int lensvp_uart_getc_blocking(void) {
  int c;
  while ((c = lensvp_uart_getc()) < 0) {
  }
  return c;
}

void lensvp_uart_flush(void) {
  if (!tx_since_flush) return;
  while (!(uart_read(LENSVP_UART_LSR) & LENSVP_UART_LSR_TEMT)) {
  }
  tx_since_flush = 0;
}

/* ---- printf --------------------------------------------------------------------------- */
#define FLAG_LEFT 1u /* '-' */
#define FLAG_ZERO 2u /* '0' */

struct field {
  unsigned flags;
  int width;
  int prec; /* < 0: none */
};

static void put_repeat(char c, int count) {
  for (int i = 0; i < count; ++i) lensvp_uart_putc(c);
}

static void put_chars(const char *s, int len) {
  for (int i = 0; i < len; ++i) lensvp_uart_putc(s[i]);
}

/* prefix ("-", "0x" or ""), zeros, body, padded with spaces to the width; returns the length. */
static int put_field(const struct field *f, const char *prefix, const char *body, int len, int numeric) {
  int plen = 0;
  while (prefix[plen]) ++plen;
  int zeros = 0;
  if (numeric && f->prec >= 0)
    zeros = f->prec - len;
  else if (numeric && (f->flags & FLAG_ZERO) && !(f->flags & FLAG_LEFT))
    zeros = f->width - plen - len;
  if (zeros < 0) zeros = 0;
  int pad = f->width - plen - zeros - len;
  if (pad < 0) pad = 0;
  const int left = (f->flags & FLAG_LEFT) ? 0 : pad;
  put_repeat(' ', left);
  put_chars(prefix, plen);
  put_repeat('0', zeros);
  put_chars(body, len);
  put_repeat(' ', pad - left);
  return plen + zeros + len + pad;
}

static int parse_count(const char **p) {
  int v = 0;
  while (**p >= '0' && **p <= '9') v = v * 10 + (*(*p)++ - '0');
  return v;
}

int vprintf(const char *__restrict format, va_list ap) {
  const char *fmt = format;
  int n = 0;
  while (*fmt) {
    if (*fmt != '%') {
      lensvp_uart_putc(*fmt++);
      ++n;
      continue;
    }
    const char *spec = fmt++;
    struct field f = {0u, 0, -1};
    for (;; ++fmt) {
      if (*fmt == '-') f.flags |= FLAG_LEFT;
      else if (*fmt == '0') f.flags |= FLAG_ZERO;
      else break;
    }
    if (*fmt == '*') {
      ++fmt;
      f.width = va_arg(ap, int);
      if (f.width < 0) {
        f.flags |= FLAG_LEFT;
        f.width = -f.width;
      }
    } else {
      f.width = parse_count(&fmt);
    }
    if (*fmt == '.') {
      ++fmt;
      if (*fmt == '*') {
        ++fmt;
        f.prec = va_arg(ap, int);
        if (f.prec < 0) f.prec = -1;
      } else {
        f.prec = parse_count(&fmt);
      }
    }
    int longs = 0;
    for (; *fmt == 'l'; ++fmt) ++longs; /* 'l': long is 32 bits on ilp32 */
    const char conv = *fmt;
    if (conv) ++fmt;
    const int integer = conv == 'd' || conv == 'i' || conv == 'u' || conv == 'x' || conv == 'X' || conv == 'p';
    if (integer && longs < 2) {
      const char *prefix = "";
      unsigned base = (conv == 'x' || conv == 'X' || conv == 'p') ? 16u : 10u;
      uint32_t v;
      if (conv == 'p') { /* every address in full: 0x and 8 digits */
        v = (uint32_t)(uintptr_t)va_arg(ap, void *);
        prefix = "0x";
        f.prec = 8;
      } else if (conv == 'd' || conv == 'i') {
        const long sv = longs ? va_arg(ap, long) : va_arg(ap, int);
        v = sv < 0 ? 0u - (uint32_t)sv : (uint32_t)sv;
        if (sv < 0) prefix = "-";
      } else {
        v = longs ? (uint32_t)va_arg(ap, unsigned long) : va_arg(ap, unsigned);
      }
      const char *digit = conv == 'X' ? "0123456789ABCDEF" : "0123456789abcdef";
      char buf[10]; /* 4294967295 */
      int i = (int)sizeof buf;
      if (v != 0 || f.prec != 0) { /* as C's printf: precision 0 prints the value 0 as nothing */
        do {
          buf[--i] = digit[v % base];
          v /= base;
        } while (v);
      }
      n += put_field(&f, prefix, buf + i, (int)sizeof buf - i, 1);
    } else if (conv == 's' && !longs) {
      const char *s = va_arg(ap, const char *);
      if (!s) s = "(null)";
      int len = 0;
      while (s[len] && (f.prec < 0 || len < f.prec)) ++len;
      n += put_field(&f, "", s, len, 0);
    } else if (conv == 'c' && !longs) {
      const char c = (char)va_arg(ap, int);
      n += put_field(&f, "", &c, 1, 0);
    } else if (conv == '%') {
      lensvp_uart_putc('%');
      ++n;
    } else { /* unsupported - %lld: 64-bit decimal needs libgcc's division: shown as written */
      if (integer) (void)va_arg(ap, long long);
      put_chars(spec, (int)(fmt - spec));
      n += (int)(fmt - spec);
    }
  }
  return n;
}

int printf(const char *__restrict fmt, ...) {
  va_list ap;
  va_start(ap, fmt);
  const int n = vprintf(fmt, ap);
  va_end(ap);
  return n;
}

int puts(const char *s) {
  int n = 0;
  while (s[n]) lensvp_uart_putc(s[n++]);
  lensvp_uart_putc('\n');
  return n + 1;
}

int putchar(int c) {
  lensvp_uart_putc(c);
  return (unsigned char)c;
}
