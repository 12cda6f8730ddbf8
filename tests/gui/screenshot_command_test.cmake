# hoi synth, then hoi-workbench SEQ --frame 3 --screenshot OUT.png under Xvfb; the PNG must
# exist and be large; a missing sequence must exit with code 2.
file(REMOVE_RECURSE ${OUT_DIR})
execute_process(COMMAND ${HOI} synth --scenario demo --frames 5 --out ${OUT_DIR}/demo RESULT_VARIABLE rc)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hoi synth failed: ${rc}")
endif()
set(launcher ${LAUNCHER})
execute_process(COMMAND ${launcher} ${WORKBENCH} ${OUT_DIR}/demo --frame 3 --screenshot ${OUT_DIR}/shot.png
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hoi-workbench --screenshot failed (${rc}): ${err}")
endif()
file(SIZE ${OUT_DIR}/shot.png size)
if(size LESS 20000)
  message(FATAL_ERROR "screenshot is suspiciously small (${size} bytes)")
endif()
execute_process(COMMAND ${launcher} ${WORKBENCH} ${OUT_DIR}/missing --screenshot ${OUT_DIR}/no.png
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "missing sequence: expected exit code 2, got ${rc}")
endif()
if(NOT err MATCHES "missing")
  message(FATAL_ERROR "missing sequence: message does not name the folder: ${err}")
endif()
message(STATUS "screenshot ${size} bytes; missing sequence -> exit 2: ${err}")

# No display at all: a clear message and exit code 2 instead of Qt's abort; --help still works.
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM
  ${WORKBENCH} ${OUT_DIR}/demo RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2 OR NOT err MATCHES "needs a display")
  message(FATAL_ERROR "no display: expected exit code 2 and a message, got ${rc}: ${err}")
endif()
execute_process(COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM
  ${WORKBENCH} --help RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0 OR NOT out MATCHES "--screenshot")
  message(FATAL_ERROR "no display: --help should print the options, got ${rc}: ${out} ${err}")
endif()

# --profile-scrub K: scrubs, prints the median redraw time on its last line, exits 0.
execute_process(COMMAND ${launcher} ${WORKBENCH} ${OUT_DIR}/demo --profile-scrub 6
  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "hoi-workbench --profile-scrub failed (${rc}): ${err}")
endif()
string(STRIP "${out}" out)
string(REGEX MATCH "[^\n]*$" last_line "${out}")
if(NOT last_line MATCHES "^median redraw ms: [0-9]+\\.[0-9]+$")
  message(FATAL_ERROR "--profile-scrub: unexpected last line '${last_line}'")
endif()
execute_process(COMMAND ${launcher} ${WORKBENCH} ${OUT_DIR}/demo --profile-scrub zero
  RESULT_VARIABLE rc ERROR_VARIABLE err)
if(NOT rc EQUAL 2)
  message(FATAL_ERROR "--profile-scrub zero: expected exit code 2, got ${rc}")
endif()
message(STATUS "profile-scrub: ${last_line}")
