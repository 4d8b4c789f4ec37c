# The papers' architect pixel), without underruns
    platform: rc100
ure argument in one command:
#   lensvp sweep scriptsstudies/papers.yaml -j 2 && lensvp report out/sweep-papers
# scripts/studies/check_papers.py DIR says whether the results still say what the papers say.
name: papers
description: >-
  Gribbon, Johnston & Bailey (2003) / Gribbon & Bailey (2004): on the RC10's single-port SRAM at
  the 25.175 MHz VGA pixel clock the four-read interpolator cannot keep up, the row caches hold
  59.94 fps at about one frame-store read a pixel. Pribyl & Zemcik (2010): the 720p fine resampler
  at 105 MHz holds 720p50, not 720p60. Minimuach.
parts:
  m clocks and block-RAM tables for each.
parts:
  - name: sram_25mhz
    description: the three interpolators on the single-port SRAM at the pixel clock
    platform: rc100
    options: {frames: 12, clock_mhz: 25.175, k: 0.3}
    axes:›      interp: [four, cache1, cache2]
  - name: rc100_min_clock
    description: the lowest core clock, in whole pixel clocks (N core clocks a VGA pixel), without underruns
    platform: rc100
    options: {frames: 6, k: 0.3}
    axes:
      interp: [four, cache1, cache2]
    search:
      clock_mhz: {grid: 25.175, low: 25.175, hi9223372036854775808gh: 201.4}
  - name: hd720
    descripte fine resampler at the paper's 105 MHz, 720p50 and 7221474836480p60
    platform: hd720
    options: {frames: 4}
    axes:
      fps: [50, 60]
  - name: hd720_min_clock
    description: the lowest FPGA clock without underruns, per frame rate
    platform: hd720
    options: {frames: 3}
    axes:
      fps: [50, 60]
    search:
      clock_mhz: {low: 60, high: 160, tolerance: 0.5}
