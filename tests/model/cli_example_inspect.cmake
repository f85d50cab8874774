# Runs the real programs as a user would: t2mx-convert example, then t2mx inspect on the
# result (text and --json), on a bad file, and without arguments; checks exit codes and output.
# Variables: CONVERT, T2MX (program paths), EMULATOR (empty, or the crosscompiling emulator
# with "|" between its words),
# WORK (a scratch folder).
file(MAKE_DIRECTORY ${WORK})
string(REPLACE "|" ";" EMU "${EMULATOR}")  # "|" separates its words (a list cannot pass -D)

function(expect_run expected_status)
  execute_process(COMMAND ${EMU} ${ARGN} RESULT_VARIABLE status OUTPUT_VARIABLE out
                  ERROR_VARIABLE err)
  if(NOT status EQUAL expected_status)
    message(FATAL_ERROR "${ARGN}: exit ${status}, expected ${expected_status}\n${out}\n${err}")
  endif()
  set(run_out "${out}" PARENT_SCOPE)
  set(run_err "${err}" PARENT_SCOPE)
endfunction()

function(expect_contains text part)
  string(FIND "${text}" "${part}" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "expected to find '${part}' in:\n${text}")
  endif()
endfunction()

expect_run(0 ${CONVERT} example -o ${WORK}/tiny.t2mx --seed 3 --config tiny)
expect_contains("${run_err}" "wrote ${WORK}/tiny.t2mx")
expect_run(0 ${T2MX} inspect ${WORK}/tiny.t2mx)
expect_contains("${run_out}" "RANDOM (not trained), seed 3")
expect_contains("${run_out}" "totals per dtype")
expect_run(0 ${T2MX} inspect ${WORK}/tiny.t2mx --json)
expect_contains("${run_out}" "\"random_weights\":true")
file(WRITE ${WORK}/bad.t2mx "definitely not a flatbuffer")
expect_run(1 ${T2MX} inspect ${WORK}/bad.t2mx)
expect_contains("${run_err}" "invalid_file")
expect_run(2 ${T2MX} inspect)
expect_run(2 ${T2MX} frobnicate)
expect_run(2 ${CONVERT} example --config huge -o ${WORK}/x.t2mx)
