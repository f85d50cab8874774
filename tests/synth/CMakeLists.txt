# Synthetic benchmark tests (host tool: skipped in runtime-only and aarch64 builds).
t2mx_add_test(synth_test HOST_ONLY WRITES_FILES
  SOURCES synth_test_support.cc caption_test.cc plausibility_test.cc coupling_test.cc
          subset_test.cc determinism_test.cc jitter_test.cc standin_rig_test.cc
  LIBS t2mx_synth t2mx_data t2mx_rig t2mx_motion)
