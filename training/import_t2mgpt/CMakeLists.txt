# training/import_t2mgpt: reads T2M-GPT's released torch.save files (zip + pickle, without
# Python) into our body expert and single-branch GPT, and writes our checkpoints.
# t2mx_torch_save_format: the torch-free zip container (over runtime/export's zip reader)
# and pickle subset (quick to compile).
add_library(t2mx_torch_save_format STATIC torch_zip_archive.cc torch_pickle.cc)
target_link_libraries(t2mx_torch_save_format PUBLIC t2mx_core PRIVATE t2mx_zip_archive)
t2mx_warnings(t2mx_torch_save_format)

# t2mx_import_t2mgpt: tensors, the key mapping and the import pipeline (LibTorch).
if(NOT T2MX_WITH_TORCH)
  return()
endif()
add_library(t2mx_import_t2mgpt STATIC torch_state_dict.cc t2mgpt_mapping.cc t2mgpt_import.cc)
target_link_libraries(t2mx_import_t2mgpt
  PUBLIC t2mx_torch_save_format t2mx_models t2mx_train t2mx_export t2mx_platform ${TORCH_LIBRARIES})
t2mx_warnings(t2mx_import_t2mgpt)
target_precompile_headers(t2mx_import_t2mgpt PRIVATE <torch/torch.h>)
