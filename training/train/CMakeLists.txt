# training/train: the training loop of t2mx-train, its checkpoints, batch sampler, progress
# line, CSV log and loss-curve image, and the stages (one per trained model).
# t2mx_train_support: the torch-free parts (fast to compile, testable without LibTorch).
add_library(t2mx_train_support STATIC
  batch_sampler.cc
  loss_curve_png.cc
  training_progress.cc)
target_link_libraries(t2mx_train_support PUBLIC t2mx_core t2mx_platform PRIVATE ZLIB::ZLIB)
t2mx_warnings(t2mx_train_support)

# t2mx_train: checkpoints and the loop (LibTorch).
add_library(t2mx_train STATIC
  checkpoint.cc
  trainer.cc)
target_link_libraries(t2mx_train PUBLIC t2mx_train_support t2mx_model_config ${TORCH_LIBRARIES})
t2mx_warnings(t2mx_train)
target_precompile_headers(t2mx_train PRIVATE <torch/torch.h>)
