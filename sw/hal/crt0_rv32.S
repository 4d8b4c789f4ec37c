/* Start-up code of the bare-metal rv32imc firmware: reset entry and the trap entry/exit.
 * Reset: gp = __global_pointer$ (the linker relaxes small-data accesses against it), sp at the
 * top of the stack, mtvec, .data copied when its load address differs, .bss cleared, then
 * lensvp_start().  Trap: the caller-saved registers are saved on the stack (the C handler
 * keeps the rest, by the ABI), lensvp_trap(mcause, mepc, mtval) returns where to resume. */
  /* Unwind tables for the debugger only: .debug_frame is not loaded (an .eh_frame would be). */
  .cfi_sections .debug_frame
  .section .text.start, "ax"
  .globl _start
  .type _start, @function
_start:
  .option push
  .option norelax
  la gp, __global_pointer$
  .option pop
  la sp, __stack_top
  la t0, lensvp_trap_entry
  csrw mtvec, t0
  la a0, __data_load
  la a1, __data_start
  la a2, __data_end
  beq a0, a1, 2f
1:
  bgeu a1, a2, 2f
  lw t0, 0(a0)
  sw t0, 0(a1)
  addi a0, a0, 4
  addi a1, a1, 4
  j 1b
2:
  la a0, __bss_start
  la a1, __bss_end
3:
  bgeu a0, a1, 4f
  sw zero, 0(a0)
  addi a0, a0, 4
  j 3b
4:
  call lensvp_start
5:
  wfi
  j 5b
  .size _start, . - _start

  .text
  .balign 4
  .globl lensvp_trap_entry
  .type lensvp_trap_entry, @function
  /* The interrupted code is this frame's caller: its pc is mepc (DWARF 4096 + 0x341, the
   * return column), its sp the CFA, its registers where they are saved below - so gdb's
   * backtrace from a handler reaches the code the trap interrupted. */
lensvp_trap_entry:
  .cfi_startproc
  .cfi_signal_frame
  .cfi_return_column 4929
  .cfi_def_cfa sp, 0
  addi sp, sp, -64
  .cfi_def_cfa_offset 64
  sw ra, 0(sp)
  .cfi_offset ra, -64
  sw t0, 4(sp)
  .cfi_offset t0, -60
  sw t1, 8(sp)
  .cfi_offset t1, -56
  sw t2, 12(sp)
  .cfi_offset t2, -52
  sw a0, 16(sp)
  .cfi_offset a0, -48
  sw a1, 20(sp)
  .cfi_offset a1, -44
  sw a2, 24(sp)
  .cfi_offset a2, -40
  sw a3, 28(sp)
  .cfi_offset a3, -36
  sw a4, 32(sp)
  .cfi_offset a4, -32
  sw a5, 36(sp)
  .cfi_offset a5, -28
  sw a6, 40(sp)
  .cfi_offset a6, -24
  sw a7, 44(sp)
  .cfi_offset a7, -20
  sw t3, 48(sp)
  .cfi_offset t3, -16
  sw t4, 52(sp)
  .cfi_offset t4, -12
  sw t5, 56(sp)
  .cfi_offset t5, -8
  sw t6, 60(sp)
  .cfi_offset t6, -4
  csrr a0, mcause
  csrr a1, mepc
  csrr a2, mtval
  call lensvp_trap
  csrw mepc, a0
  lw ra, 0(sp)
  lw t0, 4(sp)
  lw t1, 8(sp)
  lw t2, 12(sp)
  lw a0, 16(sp)
  lw a1, 20(sp)
  lw a2, 24(sp)
  lw a3, 28(sp)
  lw a4, 32(sp)
  lw a5, 36(sp)
  lw a6, 40(sp)
  lw a7, 44(sp)
  lw t3, 48(sp)
  lw t4, 52(sp)
  lw t5, 56(sp)
  lw t6, 60(sp)
  addi sp, sp, 64
  .cfi_def_cfa_offset 0
  mret
  .cfi_endproc
  .size lensvp_trap_entry, . - lensvp_trap_entry
