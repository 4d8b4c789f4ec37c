/* lensvp_fw.h - firmware of the lens-distortion correction hardware (C11, freestanding,
 * integer only): LUT generation, register parameters, the driver and the application.
 */
#ifndef LENSVP_FW_H
#define LENSVP_FW_H

#include <stdint.h>

#ifdef __cplusplus
extern "C" {
#endif

/* ---- Magnification LUT, integer only --------------------------------------------------
 * Entry i: M solves s M^3 + M - 1 = 0 for s = i/256; T[i] = round(M 2^17) - (2^16 + 1),
 * clamped to 0..0xFFFF (bit-identical to core::MagnificationLut).                         */
uint16_t lensvp_lut_entry(unsigned index);
void lensvp_lut_build(uint16_t table[256]);

/* ---- Register parameters, as core::make_pipeline_params computes them ------------------ */
#define LENSVP_FW_NORM_CORNER 0u /* r_u^2 = 1 at the half diagonal */
#define LENSVP_FW_NORM_EDGE   1u /* r_u^2 = 1 at the left/right edge */

struct lensvp_params {
  uint32_t width, height;
  uint32_t cx2, cy2;     /* centre, half pixels */
  uint32_t k_q16;
  uint32_t norm, norm_shift;
};
/* Fills norm/norm_shift for the size and normalisation; cx2/cy2 are the image centre. */
void lensvp_params_init(struct lensvp_params *p, uint32_t width, uint32_t height, unsigned norm_mode);
/* Largest k*r_u^2 (Q0.16) over the raster's four corners, by the pipeline's arithmetic. */
uint64_t lensvp_params_max_kr2(const struct lensvp_params *p, uint32_t k_q16);
/* 1 when k keeps k*r_u^2 < 1 everywhere. */
int lensvp_params_k_ok(const struct lensvp_params *p, uint32_t k_q16);

/* ---- Driver ---------------------------------------------------------------------------- */
int lensvp_drv_probe(void);                       /* 1 when ID reads "LVP1" */
void lensvp_drv_load_lut(const uint16_t table[256]); /* block RAM, then LUT_CTRL.VALID */
void lensvp_drv_write_geometry(const struct lensvp_params *p); /* CENTRE, NORM, NORM_SHIFT */
void lensvp_drv_write_k(uint32_t k_q16);
void lensvp_drv_enable(unsigned interp, int swap_vsync);
uint32_t lensvp_drv_status(void);
uint32_t lensvp_drv_take_irqs(void);              /* reads and clears (W1C) IRQ_STATUS */
int lensvp_drv_pop_key(void);                     /* key code, or -1 when the FIFO is empty */
void lensvp_drv_set_fw_status(uint32_t v);

/* ---- Application ----------------------------------------------------------------------- */
struct lensvp_fw_config {
  uint32_t width, height;    /* 640 x 480 on the RC100 */
  unsigned norm_mode;        /* LENSVP_FW_NORM_* */
  int32_t cx2, cy2;          /* centre in half pixels; < 0: image centre */
  uint32_t k_q16;            /* boot k */
  uint32_t k_step_q16;       /* per key press */
  unsigned interp;           /* LENSVP_INTERP_* */
  int swap_vsync;
  int fault_enable_before_lut; /* test: the wrong boot order (enable, then load the LUT) */
};
void lensvp_fw_default_config(struct lensvp_fw_config *c);

struct lensvp_fw_state {
  uint32_t in_frames, vsyncs, keys, k_refused, errors;
  uint32_t k_q16;            /* the k running (last accepted) */
  uint32_t last_status;
  uint32_t keys_ignored;     /* keys that are neither '+' nor '-' (counted in keys too) */
};
extern struct lensvp_fw_state lensvp_fw;

/* Boots the hardware; returns 0, or a negative value when it is not there / refused. */
int lensvp_fw_boot(const struct lensvp_fw_config *c);
/* Serves one round of pending interrupts (the interrupt handler). */
void lensvp_fw_isr(void);
/* Boot, then serve interrupts for ever. */
void lensvp_fw_main(const struct lensvp_fw_config *c);

#ifdef __cplusplus
}
#endif

#endif /* LENSVP_FW_H */
