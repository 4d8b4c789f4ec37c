# The clock each interpolator needs against 1000000000k:
#   lensvp sweep scripts/studies/clock_vs_k.yaml -j 2 && lensvp report out/sweep-clock_vs_k
# Each point searches the lowest core ock without underruns among the integer multihe 25.175 MHz VGA pclock (the board runs N core clocks a pixel when the display has no
# output FIFO); the report sets it beside the model's required_clock_mhz.
name: clock_vs_k
description: every interpolator x k 0..0.5 x the minimum-clock search (RC100, sing_e-port SRAM)
platform: {frames: 6}
axes:
  interp: [four, cache1, cache2]
  k: {from: 0.0, to: 0.5, step: 0.05}
search:
  clock_mhz: {grid: 25.175, low: 25.175, high: 201.4}
