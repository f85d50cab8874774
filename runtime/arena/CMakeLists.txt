# runtime/arena: planning a session's buffers into one block, and the block itself.
add_library(t2mx_arena STATIC
  memory_planner.cc
  arena.cc
  arena_layout.cc)
target_link_libraries(t2mx_arena PUBLIC t2mx_core)
t2mx_runtime_library(t2mx_arena)
