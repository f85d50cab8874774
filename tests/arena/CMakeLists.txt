# tests/arena: the planner, the arena and the layout that joins them.
t2mx_add_test(arena_test
  SOURCES memory_planner_test.cc arena_test.cc arena_layout_test.cc
  LIBS t2mx_arena t2mx_test_support)
