/* lensvp_regs.h - register map of the lens-distortion correction hardware.
 *
 * The single source of the map: the SystemC register model (C++) and the bare-metal
 * firmware (C11, rv32) both include this file.  Constants only, no code.
 *
 * All registers are 32 bits wide; accesses must be 4 bytes, 4-byte aligned.
 * Offsets are bytes from LENSVP_REGS_BASE.
 */
#ifndef LENSVP_REGS_H
#define LENSVP_REGS_H

#include <stdint.h>

/* ---- Address map ------------------------------------------------------------------- */
#define LENSVP_REGS_BASE        UINT32_C(0x40000000) /* control/status registers          */
#define LENSVP_REGS_SIZE        UINT32_C(0x00001000) /* window; unused offsets: error     */
#define LENSVP_LUT_BASE         UINT32_C(0x40010000) /* magnification LUT block RAM       */
#define LENSVP_LUT_ENTRIES      256u                 /* words                             */
#define LENSVP_LUT_STRIDE       4u                   /* bytes per entry                   */
#define LENSVP_LUT_SIZE         UINT32_C(0x00000400) /* ENTRIES * STRIDE                  */
#define LENSVP_LUT_ENTRY_MASK   UINT32_C(0x0000FFFF) /* 16-bit entries                    */
#define LENSVP_CACHE_BASE       UINT32_C(0x40020000) /* debug window: interpolation cache */
#define LENSVP_CACHE_SIZE       UINT32_C(0x00010000) /* window reserved for it            */

/* ---- Register offsets ---------------------------------------------------------------- */
#define LENSVP_REG_ID             UINT32_C(0x00) /* RO   identification                  */
#define LENSVP_REG_CTRL           UINT32_C(0x04) /* RW   control                         */
#define LENSVP_REG_STATUS         UINT32_C(0x08) /* RO   status                          */
#define LENSVP_REG_K              UINT32_C(0x0C) /* RW   k, unsigned Q16.16              */
#define LENSVP_REG_CENTRE         UINT32_C(0x10) /* RW   centre of distortion, Q.1       */
#define LENSVP_REG_NORM           UINT32_C(0x14) /* RW   r^2 normalisation multiplier    */
#define LENSVP_REG_NORM_SHIFT     UINT32_C(0x18) /* RW   r^2 normalisation shift         */
#define LENSVP_REG_LUT_CTRL       UINT32_C(0x1C) /* RW   LUT control                     */
#define LENSVP_REG_IN_FRAMES      UINT32_C(0x20) /* RO   input frames seen               */
#define LENSVP_REG_OUT_FRAMES     UINT32_C(0x24) /* RO   output frames produced          */
#define LENSVP_REG_UNDERRUNS      UINT32_C(0x28) /* RO   output underruns                */
#define LENSVP_REG_IRQ_STATUS     UINT32_C(0x2C) /* RW1C pending interrupts              */
#define LENSVP_REG_IRQ_MASK       UINT32_C(0x30) /* RW   interrupt enables               */
#define LENSVP_REG_TORN_FRAMES    UINT32_C(0x34) /* RO   frames shown torn               */
#define LENSVP_REG_DROPPED_FRAMES UINT32_C(0x38) /* RO   frames dropped                  */
#define LENSVP_REG_KEY            UINT32_C(0x3C) /* RO   keyboard FIFO: a read pops      */
#define LENSVP_REG_FW_STATUS      UINT32_C(0x40) /* RW   firmware's own status word      */
#define LENSVP_REG_COUNT          17u            /* registers at 0x00 .. 0x40            */

/* ---- ID ------------------------------------------------------------------------------ */
#define LENSVP_ID_VALUE           UINT32_C(0x4C565031) /* "LVP1" */

/* ---- CTRL ---------------------------------------------------------------------------- */
#define LENSVP_CTRL_ENABLE        UINT32_C(0x00000001) /* bit 0                           */
#define LENSVP_CTRL_INTERP_SHIFT  1u                   /* bits [2:1]                      */
#define LENSVP_CTRL_INTERP_MASK   UINT32_C(0x00000006)
#define LENSVP_CTRL_SWAP_SHIFT    3u                   /* bit 3                           */
#define LENSVP_CTRL_SWAP          UINT32_C(0x00000008)
#define LENSVP_CTRL_WRITABLE      UINT32_C(0x0000000F) /* other bits reserved: read 0      */

/* CTRL.INTERP values */
#define LENSVP_INTERP_FOUR        0u /* four reads per output pixel                      */
#define LENSVP_INTERP_CACHE1      1u /* one-line cache                                   */
#define LENSVP_INTERP_CACHE2      2u /* two-line cache                                   */
#define LENSVP_INTERP_INVALID     3u /* kept, but sets STATUS.ERR_CONFIG                  */

/* CTRL.SWAP values */
#define LENSVP_SWAP_IMMEDIATE     0u
#define LENSVP_SWAP_VSYNC         1u

/* ---- STATUS -------------------------------------------------------------------------- */
#define LENSVP_STATUS_RUNNING       UINT32_C(0x00000001) /* bit 0                         */
#define LENSVP_STATUS_WRITE_BANK    UINT32_C(0x00000002) /* bit 1                         */
#define LENSVP_STATUS_READ_BANK     UINT32_C(0x00000004) /* bit 2                         */
#define LENSVP_STATUS_ERR_KR2_RANGE UINT32_C(0x00000100) /* bit 8: k*r_u^2 reaches >= 1   */
#define LENSVP_STATUS_ERR_NO_LUT    UINT32_C(0x00000200) /* bit 9: ENABLE without LUT     */
#define LENSVP_STATUS_ERR_CONFIG    UINT32_C(0x00000400) /* bit 10: invalid field value   */
#define LENSVP_STATUS_ERR_MASK      UINT32_C(0x00000700)
#define LENSVP_STATUS_DEFINED       UINT32_C(0x00000707) /* all other bits read 0         */

/* ---- K ------------------------------------------------------------------------------- */
#define LENSVP_K_FRAC_BITS          16u /* unsigned Q16.16 */

/* ---- CENTRE (half pixels, Q.1, unsigned) --------------------------------------------- */
#define LENSVP_CENTRE_CX2_SHIFT     0u
#define LENSVP_CENTRE_CX2_MASK      UINT32_C(0x0000FFFF)
#define LENSVP_CENTRE_CY2_SHIFT     16u
#define LENSVP_CENTRE_CY2_MASK      UINT32_C(0xFFFF0000)

/* ---- NORM / NORM_SHIFT: r2n = (r2q * NORM) >> NORM_SHIFT ------------------------------ */
#define LENSVP_NORM_SHIFT_MASK      UINT32_C(0x0000003F) /* bits [5:0] */

/* ---- LUT_CTRL ------------------------------------------------------------------------ */
#define LENSVP_LUT_CTRL_VALID       UINT32_C(0x00000001) /* set by firmware after loading */

/* ---- IRQ_STATUS (RW1C) / IRQ_MASK (RW) ------------------------------------------------- */
#define LENSVP_IRQ_IN_FRAME_END     UINT32_C(0x00000001) /* bit 0                         */
#define LENSVP_IRQ_VSYNC            UINT32_C(0x00000002) /* bit 1                         */
#define LENSVP_IRQ_ERROR            UINT32_C(0x00000004) /* bit 2                         */
#define LENSVP_IRQ_KEY              UINT32_C(0x00000008) /* bit 3: key FIFO not empty     */
#define LENSVP_IRQ_ALL              UINT32_C(0x0000000F)

/* ---- KEY (RO; a read pops the PS/2-style keyboard's FIFO) ------------------------------ */
#define LENSVP_KEY_CODE_MASK        UINT32_C(0x000000FF) /* [7:0] ASCII of the key        */
#define LENSVP_KEY_VALID            UINT32_C(0x00000100) /* [8] an event was popped        */
#define LENSVP_KEY_FIFO_DEPTH       16u                  /* events; more are dropped       */

/* ---- FW_STATUS (RW, written by the firmware, read by the host/debugger) ---------------- */
#define LENSVP_FW_STATUS_BOOTED     UINT32_C(0x00000001) /* boot sequence done            */
#define LENSVP_FW_STATUS_K_REFUSED  UINT32_C(0x00000002) /* last requested k refused       */
#define LENSVP_FW_STATUS_HW_ERROR   UINT32_C(0x00000004) /* STATUS showed an error        */

#endif /* LENSVP_REGS_H */
