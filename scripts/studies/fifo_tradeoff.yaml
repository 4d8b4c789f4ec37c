# Which interpolator, with which output FIFO, for the RC100: the core clock each design needs
# against the block RAMs it takes, and the designs no other beats in both (the Pareto view).
#   lensvp sweep scripts/studies/fifo_tradeoff.yaml -j 2 && lensvp report out/sweep-fifo_tradeoff
# The plots are the study's own (plots:, pareto:; scripts/studies/README.md, "Plots and the
# Pareto view"): only these two and the Pareto view (a `- defaults` entry would add the ones the
# report derives from the axes).
name: fifo_tradeoff
description: >-
  RC100 at k = 0.3: every interpolator without an output FIFO (lock-step) and with 16 (distributed
  RAM), 64 and 256 pixels (block RAM) - the clock each needs against the block RAMs it takes
platform: rc100
options: {frames: 4, k: 0.3}
axes:
  interp: [four, cache1, cache2]
  output_fifo: [0, 16, 64, 256]
plots:
  - title: Clock needed against the output FIFO
    x: output_fifo
    y: required_clock_mhz
    series: interp
    ref: pixel_clock
  - {title: Block RAMs per design, x: design, y: bram_blocks.needed, kind: bar, ref: device_bram}
pareto:
  objectives: {required_clock_mhz: min, bram_blocks.needed: min}
