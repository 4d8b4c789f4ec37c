# The 2003 design with its frame store in a DRAM instead of two single-port SRAMs (models/dram):
#   lensvp sweep scripts/studies/rc100_on_dram.yaml -j 2 && lensvp report out/sweep-rc100_on_dram
# Each interpolator at the clock it needs on the SRAM (four: 4 x the pixel clock), on every
# DRAM preset, with the display locked to the scan (no output FIFO) or behind a 64-pixel FIFO,
# and a read pipeline one closed-row read deep (read_ahead_ns 0) or 1 us deep.
name: rc100_on_dram
description: >-
  RC100 with its two frame-store banks in one external DRAM: which preset holds 59.94 fps with
  each interpolator, and the bandwidth each uses. Scan-locked reads one closed-row latency
  ahead meet a refresh every line (tREFI is shorter than a VGA line) and underrun on every
  preset; a 64-pixel output FIFO absorbs it everywhere, a 1 us read pipeline on DDR4 and LPDDR4.
parts:
  - name: sram
    description: the paper's single-port SRAM banks, for reference
    platform: rc100
    options: {frames: 12, k: 0.3}
    axes:
      interp: [cache1, cache2]
      output_fifo.depth: [0, 64]
  - name: sram_four
    description: the four-read interpolator on the SRAM at the 100.7 MHz it needs
    platform: rc100
    options: {frames: 12, k: 0.3, clock_mhz: 100.7}
    axes:
      interp: [four]
      output_fifo.depth: [0, 64]
  - name: ddr
    description: the row caches at the pixel clock, frame store in DRAM
    platform: rc100
    options: {frames: 12, k: 0.3, frame_store.kind: ddr}
    axes:
      frame_store.dram.preset: [ddr3-1600-x16, ddr4-2400-x64, ddr4-3200-x64, lpddr4-4266-x32]
      interp: [cache1, cache2]
      output_fifo.depth: [0, 64]
      frame_store.dram.read_ahead_ns: [0, 1000]
  - name: ddr_four
    description: the four-read interpolator at 100.7 MHz, frame store in DRAM
    platform: rc100
    options: {frames: 12, k: 0.3, clock_mhz: 100.7, frame_store.kind: ddr}
    axes:
      frame_store.dram.preset: [ddr3-1600-x16, ddr4-2400-x64, ddr4-3200-x64, lpddr4-4266-x32]
      interp: [four]
      output_fifo.depth: [0, 64]
      frame_store.dram.read_ahead_ns: [0, 1000]
