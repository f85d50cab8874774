# runtime/session: text in, SMPL-X frames out as they become final: the GPT, a streaming
# decoder per modality and the motion assembler behind one arena.
add_library(t2mx_session STATIC motion_session.cc)
target_link_libraries(t2mx_session PUBLIC t2mx_gpt t2mx_vq t2mx_motion t2mx_model t2mx_arena)
t2mx_runtime_library(t2mx_session)
