/* The application: boots the correction hardware, then serves its interrupts (frame
 * counting, key presses stepping k up and down as the 2003 board did). */
#include "lensvp_fw.h"
#include "lensvp_hal.h"
#include "lensvp_regs.h"

struct lensvp_fw_state lensvp_fw;

static struct lensvp_params g_params;
static uint32_t g_k_step;
static uint32_t g_fw_status;
static uint16_t g_lut[256];

void lensvp_fw_default_config(struct lensvp_fw_config *c) {
  c->width = 640;
  c->height = 480;
  c->norm_mode = LENSVP_FW_NORM_CORNER;
  c->cx2 = -1;
  c->cy2 = -1;
  c->k_q16 = 19661; /* 0.3 */
  c->k_step_q16 = 3277; /* 0.05 */
  c->interp = LENSVP_INTERP_CACHE1;
  c->swap_vsync = 0;
  c->fault_enable_before_lut = 0;
}

static void set_fw_status(uint32_t set, uint32_t clear) {
  g_fw_status = (g_fw_status & ~clear) | set;
  lensvp_drv_set_fw_status(g_fw_status);
}

/* Writes k when k*r_u^2 stays inside the table; otherwise leaves the running k alone. */
static int request_k(uint32_t k_q16) {
  if (!lensvp_params_k_ok(&g_params, k_q16)) {
    ++lensvp_fw.k_refused;
    set_fw_status(LENSVP_FW_STATUS_K_REFUSED, 0);
    return -1;
  }
  lensvp_drv_write_k(k_q16);
  lensvp_fw.k_q16 = k_q16;
  set_fw_status(0, LENSVP_FW_STATUS_K_REFUSED);
  return 0;
}

static void check_hw_status(void) {
  const uint32_t s = lensvp_drv_status();
  lensvp_fw.last_status = s;
  if (s & LENSVP_STATUS_ERR_MASK) {
    ++lensvp_fw.errors;
    set_fw_status(LENSVP_FW_STATUS_HW_ERROR, 0);
  }
}

int lensvp_fw_boot(const struct lensvp_fw_config *c) {
  struct lensvp_fw_state zero = {0};
  lensvp_fw = zero;
  g_fw_status = 0;
  if (!lensvp_drv_probe()) return -1;
  lensvp_params_init(&g_params, c->width, c->height, c->norm_mode);
  if (c->cx2 >= 0) g_params.cx2 = (uint32_t)c->cx2;
  if (c->cy2 >= 0) g_params.cy2 = (uint32_t)c->cy2;
  g_k_step = c->k_step_q16;
  hal_write32(LENSVP_REGS_BASE + LENSVP_REG_IRQ_MASK, LENSVP_IRQ_ALL);
  if (c->fault_enable_before_lut) lensvp_drv_enable(c->interp, c->swap_vsync); /* the bug under test */
  lensvp_lut_build(g_lut);
  lensvp_drv_load_lut(g_lut);
  lensvp_drv_write_geometry(&g_params);
  int rc = 0;
  if (request_k(c->k_q16) != 0) {
    rc = -2; /* refused: run the identity (k = 0) and say so */
    lensvp_drv_write_k(0);
    lensvp_fw.k_q16 = 0;
  }
  if (!c->fault_enable_before_lut) lensvp_drv_enable(c->interp, c->swap_vsync);
  check_hw_status();
  set_fw_status(LENSVP_FW_STATUS_BOOTED, 0);
  return rc;
}

void lensvp_fw_isr(void) {
  const uint32_t pending = lensvp_drv_take_irqs();
  if (pending & LENSVP_IRQ_IN_FRAME_END) ++lensvp_fw.in_frames;
  if (pending & LENSVP_IRQ_VSYNC) ++lensvp_fw.vsyncs;
  if (pending & LENSVP_IRQ_ERROR) check_hw_status();
  if (pending & LENSVP_IRQ_KEY) {
    for (int key; (key = lensvp_drv_pop_key()) >= 0;) {
      ++lensvp_fw.keys;
      if (key == '+') {
        (void)request_k(lensvp_fw.k_q16 + g_k_step);
      } else if (key == '-') {
        (void)request_k(lensvp_fw.k_q16 > g_k_step ? lensvp_fw.k_q16 - g_k_step : 0u);
      } else {
        ++lensvp_fw.keys_ignored;
      }
    }
  }
}

void lensvp_fw_main(const struct lensvp_fw_config *c) {
  (void)lensvp_fw_boot(c);
  for (;;) {
    hal_wait_for_interrupt();
    lensvp_fw_isr();
  }
}
