/* Register parameters in integers, as core::make_pipeline_params computes them
 * (models/core/mapping.cpp): centre in half pixels, norm = round(2^(16+shift) / R2q) with the
 * largest shift (< 47) that keeps 2^(17+shift) / R2q below 2^32.  No 64-bit division (a
 * bare-metal rv32 has no libgcc here): a shift-subtract 64/32 divide instead. */
#include "lensvp_fw.h"

static uint64_t udiv64_32(uint64_t n, uint32_t d) {
  uint64_t q = 0, r = 0;
  for (int b = 63; b >= 0; --b) {
    r = (r << 1) | ((n >> b) & 1u);
    if (r >= d) { r -= d; q |= (uint64_t)1 << b; }
  }
  return q;
}

void lensvp_params_init(struct lensvp_params *p, uint32_t width, uint32_t height, unsigned norm_mode) {
  p->width = width;
  p->height = height;
  p->cx2 = width - 1; /* round(2 (W-1)/2) */
  p->cy2 = height - 1;
  p->k_q16 = 0;
  const uint32_t r2q = norm_mode == LENSVP_FW_NORM_EDGE ? width * width : width * width + height * height;
  uint32_t shift = 0;
  while (shift < 47 && udiv64_32((uint64_t)1 << (16 + shift + 1), r2q) < ((uint64_t)1 << 32)) ++shift;
  p->norm_shift = shift;
  p->norm = (uint32_t)udiv64_32(((uint64_t)1 << (16 + shift)) + r2q / 2, r2q);
}

uint64_t lensvp_params_max_kr2(const struct lensvp_params *p, uint32_t k_q16) {
  uint64_t worst = 0;
  for (unsigned corner = 0; corner < 4; ++corner) {
    const int64_t xu = 2 * (int64_t)(corner & 1u ? p->width - 1 : 0) - (int64_t)p->cx2;
    const int64_t yu = 2 * (int64_t)(corner & 2u ? p->height - 1 : 0) - (int64_t)p->cy2;
    const uint64_t r2q = (uint64_t)(xu * xu + yu * yu);
    const uint64_t r2n = (r2q * p->norm) >> p->norm_shift;
    const uint64_t s = (r2n * k_q16) >> 16;
    if (s > worst) worst = s;
  }
  return worst;
}

int lensvp_params_k_ok(const struct lensvp_params *p, uint32_t k_q16) {
  return lensvp_params_max_kr2(p, k_q16) < ((uint64_t)1 << 16);
}
