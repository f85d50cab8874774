# Tests of training/train: the torch-free support (sampler, PNG, progress) in one quick suite,
# checkpoints and the loop (LibTorch) in another.
t2mx_add_test(train_support_test HOST_ONLY
  SOURCES batch_sampler_test.cc loss_curve_png_test.cc training_progress_test.cc
  LIBS t2mx_train_support ZLIB::ZLIB)
