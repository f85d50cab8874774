# t2mx_torch_import: reads trained run folders (LibTorch checkpoints, CLIP TorchScript) into the
# writer's FloatModel, and tokenises validation motions with its experts. The only LibTorch code
# of the converter.
add_library(t2mx_torch_import STATIC run_reader.cc validation_motions.cc)
target_link_libraries(t2mx_torch_import PUBLIC t2mx_model_writer t2mx_train_stages t2mx_synth
                                               t2mx_rig t2mx_export)
target_compile_definitions(t2mx_torch_import PRIVATE
  T2MX_CLIP_MERGES="${PROJECT_SOURCE_DIR}/assets/clip/bpe_simple_vocab_16e6.txt.gz")
t2mx_warnings(t2mx_torch_import)
