# tools/plot: tick arithmetic, figure layout and drawing (Cairo), motion previews.
t2mx_add_test(plot_test HOST_ONLY WRITES_FILES
  SOURCES axis_ticks_test.cc figure_test.cc motion_preview_test.cc
  LIBS t2mx_motion_preview t2mx_plot t2mx_motion PkgConfig::CAIRO)
