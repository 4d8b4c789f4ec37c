# The rv32 image and the host-compiled firmware, run by the board tests (firmware_tests): the same
# bus accesses (R/W, address, value, order; the times differ) and bit-identical displayed
# frames, for the boot, key presses (stepping, refused, floor) and the fault test.  Each run is
# its own process (SystemC elaborates once).   -DFW_TESTS=<firmware_tests> -DWORK=<dir>
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
set(tests FirmwareBoot.FirstCorrectedFrameOnTheDacWithinStatedTime
          FirmwareKeys.KeyStepTakesEffectOnTheNextWholeOutputFrame
          FirmwareKeys.OutOfRangeKIsRefusedThePreviousKeepsRunningAndTheErrorIsVisible
          FirmwareKeys.MinusStepsDownAndStopsAtZero
          FirmwareBanks.VsyncHandOverNeverTears
          FirmwareFaults.EnableBeforeLutIsCaughtNotSilentlyWrong)
foreach(t ${tests})
  foreach(mode host image)
    execute_process(COMMAND ${FW_TESTS} --gtest_filter=Mode/${t}/${mode} WORKING_DIRECTORY ${WORK}
                    RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err TIMEOUT 120)
    if(NOT rc EQUAL 0 OR NOT out MATCHES "1 test")
      message(FATAL_ERROR "${t}/${mode} failed (${rc}): ${out}${err}")
    endif()
    file(STRINGS ${WORK}/Mode_${t}_${mode}.trace trace_${mode})
    list(TRANSFORM trace_${mode} REPLACE "^[0-9.]+ us " "")
    file(READ ${WORK}/Mode_${t}_${mode}.frames frames_${mode})
  endforeach()
  list(LENGTH trace_image n)
  if(n LESS 200 OR NOT trace_image STREQUAL trace_host)
    message(FATAL_ERROR "${t}: the image's bus trace (${n} accesses) differs from the host-compiled firmware's")
  endif()
  if(frames_image STREQUAL "" OR NOT frames_image STREQUAL frames_host)
    message(FATAL_ERROR "${t}: other frames:\nimage\n${frames_image}\nhost\n${frames_host}")
  endif()
  message(STATUS "${t}: ${n} bus accesses and the frames the same in both modes")
endforeach()
