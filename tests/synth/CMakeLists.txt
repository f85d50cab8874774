# Synthetic benchmark tests (host tool: skipped in runtime-only and aarch64 builds).
# synth_test needs no rig (and so no runtime kernels): it is what the clang-14 preset
# (host-clang-synth) builds and runs, proving GCC and Clang write the same benchmark bytes.
t2mx_add_test(synth_test HOST_ONLY WRITES_FILES
  SOURCES synth_test_support.cc caption_test.cc plausibility_test.cc coupling_test.cc
          subset_test.cc determinism_test.cc golden_hash_test.cc jitter_test.cc
          split_rule_test.cc
  LIBS t2mx_synth t2mx_data t2mx_motion)
# The design skeleton against the stand-in rig file.
t2mx_add_test(synth_rig_test HOST_ONLY
  SOURCES synth_test_support.cc standin_rig_test.cc
  LIBS t2mx_synth t2mx_rig t2mx_motion)
