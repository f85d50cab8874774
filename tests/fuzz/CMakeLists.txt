# tests/fuzz: one libFuzzer target per parser of untrusted input (model loader + verifier, rig
# loader, tokenizer, npy, npz, BVH, packed dataset, torch.save, training config). Host only.
#
# With T2MX_FUZZ=ON (the `fuzz` preset: clang-14, -fsanitize=fuzzer,address,undefined) each
# target links libFuzzer's main; scripts/fuzz.sh runs them. In every other host build the same
# sources link replay_main.cc instead, and ctest replays the seed corpus (made at build time by
# make_fuzz_seeds with the project's own writers) plus the committed inputs under seeds/ and
# crashes/ (the minimised inputs of every bug fuzzing found) through them: label fuzz_replay.
option(T2MX_FUZZ "Build the fuzz targets with libFuzzer (clang -fsanitize=fuzzer)" OFF)
if(T2MX_RUNTIME_ONLY OR NOT TARGET t2mx_data)
  return()
endif()

add_library(t2mx_fuzz_input STATIC fuzz_input.cc)
t2mx_warnings(t2mx_fuzz_input)

# The seed corpus, written by the project's writers into <build>/tests/fuzz/seeds/<target>/.
add_executable(make_fuzz_seeds make_fuzz_seeds.cc)
target_link_libraries(make_fuzz_seeds PRIVATE t2mx_model_writer t2mx_rig_builder t2mx_export
  t2mx_data t2mx_model_config t2mx_data_fixtures t2mx_motion_fixtures t2mx_export_test_support
  t2mx_rig_test_support)
t2mx_warnings(make_fuzz_seeds)
set(T2MX_FUZZ_SEEDS ${CMAKE_CURRENT_BINARY_DIR}/seeds)
add_custom_command(OUTPUT ${T2MX_FUZZ_SEEDS}/.made
  COMMAND ${CMAKE_COMMAND} -E rm -rf ${T2MX_FUZZ_SEEDS}
  COMMAND make_fuzz_seeds ${T2MX_FUZZ_SEEDS}
  COMMAND ${CMAKE_COMMAND} -E touch ${T2MX_FUZZ_SEEDS}/.made
  DEPENDS make_fuzz_seeds
  COMMENT "Writing the fuzz seed corpus")
add_custom_target(t2mx_fuzz_seed_corpus ALL DEPENDS ${T2MX_FUZZ_SEEDS}/.made)
# The fuzz targets alone (what the fuzz preset builds). scripts/fuzz.sh takes the seed corpus
# from the host-debug-asan build when there is one (CI builds it first), else builds
# t2mx_fuzz_seed_corpus here: its writers and fixtures are most of the build time.
add_custom_target(t2mx_fuzz ALL)

set(_clip "${PROJECT_SOURCE_DIR}/assets/clip/bpe_simple_vocab_16e6.txt.gz")
set(_targets model rig tokenizer npy npz bvh packed_dataset torch_save config)
set(_libs_model t2mx_model)
set(_libs_rig t2mx_rig)
set(_libs_tokenizer t2mx_text t2mx_text_file)
set(_libs_npy t2mx_export)
set(_libs_npz t2mx_export)
set(_libs_bvh t2mx_export)
set(_libs_packed_dataset t2mx_data)
set(_libs_torch_save t2mx_torch_save_format)
set(_libs_config t2mx_model_config)
foreach(target ${_targets})
  set(name fuzz_${target})
  if(T2MX_FUZZ)
    add_executable(${name} ${name}.cc)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${name} ${name}.cc replay_main.cc)
  endif()
  target_link_libraries(${name} PRIVATE ${_libs_${target}} t2mx_fuzz_input)
  target_compile_definitions(${name} PRIVATE T2MX_CLIP_MERGES_PATH="${_clip}")
  t2mx_warnings(${name})
  add_dependencies(t2mx_fuzz ${name})
  if(NOT T2MX_FUZZ)
    set(inputs ${T2MX_FUZZ_SEEDS}/${target})
    foreach(committed seeds crashes)
      if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${committed}/${target})
        list(APPEND inputs ${CMAKE_CURRENT_SOURCE_DIR}/${committed}/${target})
      endif()
    endforeach()
    add_test(NAME fuzz_replay.${target} COMMAND ${name} ${inputs})
    set_tests_properties(fuzz_replay.${target} PROPERTIES LABELS fuzz_replay)
  endif()
endforeach()
