# training/data: the sample type, dataset readers, preprocessing and the packed dataset.
# Host-only but torch-free, so it compiles fast and its tests need no LibTorch.
add_library(t2mx_data STATIC
  motion_sample.cc
  readers/text_file.cc
  readers/modality_detection.cc
  readers/smplx_sample.cc
  readers/npz_fields.cc
  readers/motionx_reader.cc
  readers/amass_reader.cc
  readers/face_reader.cc
  readers/humanml3d_reader.cc
  readers/mixamo_joint_map.cc
  readers/bvh_reader.cc
  preprocess/frame_rate.cc
  preprocess/jitter.cc
  preprocess/mirror_sample.cc
  preprocess/split.cc
  preprocess/label_combinations.cc
  preprocess/normalization_stats.cc
  packed/packed_dataset.cc
  packed/packed_writer.cc
  packed/packed_sample_motion.cc
  import/source_format.cc
  import/dataset_import.cc
  report/dataset_report.cc
  preprocess/jitter_sweep.cc)
target_link_libraries(t2mx_data PUBLIC t2mx_core t2mx_platform t2mx_motion t2mx_export PRIVATE ZLIB::ZLIB)
t2mx_warnings(t2mx_data)

# The synthetic benchmark generator (its own folder, its own CMakeLists.txt).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/synth/CMakeLists.txt)
  add_subdirectory(synth)
endif()
