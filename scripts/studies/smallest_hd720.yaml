# The architect's "how small can it be?" for the hd720 board at 720p50 and its 105 MHz, by the
# general search (search: {param, goal, holds, range}: scripts/studies/README.md, "Searches"):
#   lensvp sweep scripts/studies/smallest_hd720.yaml -j 2 && lensvp report out/sweep-smallest_hd720
# The smallest output FIFO must be the model's 378 pixels (platform/hd720/README.md,
# Hd720.SmallestFifoFor720p50At105MHz; ctest -R study.param_search checks it).
name: smallest_hd720
description: >-
  hd720 at 720p50 and 105 MHz (the board's defaults, Pribyl & Zemcik 2010): the smallest output
  FIFO with no underruns (the model's 378 pixels), and the fewest FIR multipliers that still hold
  720p50 - as N per channel in both units, and with the vertical unit at one a tap (7) the
  fewest horizontal ones.
parts:
  - name: smallest_fifo
    description: the smallest output FIFO (pixels) with zero underruns at 720p50, 105 MHz
    platform: hd720
    options: {frames: 2}
    search: {param: output_fifo.depth, goal: min, holds: underruns == 0, range: [0, 1024]}
  - name: fewest_multipliers
    description: the fewest FIR multipliers per channel, N in both units, that hold 720p50 at 105 MHz
    platform: hd720
    options: {frames: 2}
    search: {param: unit.multipliers, format: "{}", goal: min, holds: underruns == 0, range: [1, 7]}
  - name: fewest_horizontal
    description: the vertical unit at one multiplier a tap (7), the fewest horizontal ones that hold 720p50
    platform: hd720
    options: {frames: 2}
    search: {param: unit.multipliers, format: "7,{}", goal: min, holds: underruns == 0, range: [1, 7]}
