# training/data/synth: the synthetic partially annotated benchmark (procedural SMPL-X motion,
# captions and ground-truth labels). Host-only, torch-free.
add_library(t2mx_synth STATIC
  body_actions.cc
  caption.cc
  face_expressions.cc
  hand_gestures.cc
  joint_limits.cc
  motion_plan.cc
  motion_renderer.cc
  standin_skeleton.cc
  synth_dataset_writer.cc
  synth_generator.cc
  synth_subsets.cc
  synth_vocabulary.cc)
find_package(Threads REQUIRED)
target_link_libraries(t2mx_synth PUBLIC t2mx_data t2mx_motion t2mx_core PRIVATE Threads::Threads)
t2mx_warnings(t2mx_synth)
