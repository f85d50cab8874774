# tools/plot: t2mx's plotting library (Cairo), for every image the host tools make: loss
# curves (t2mx-train), motion previews (data export; later t2mx generate --preview).
# Host-only: the runtime builds (runtime-only, aarch64) have no Cairo and no use for it.
if(T2MX_RUNTIME_ONLY)
  return()
endif()
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET GLOBAL cairo)

add_library(t2mx_plot STATIC
  axis_ticks.cc
  figure.cc
  figure_render.cc)
target_link_libraries(t2mx_plot PUBLIC t2mx_core PRIVATE t2mx_platform PkgConfig::CAIRO)
t2mx_warnings(t2mx_plot)

# Motion previews on the plot library: skeleton frames, hand close-ups, time curves.
add_library(t2mx_motion_preview STATIC motion_preview.cc)
target_link_libraries(t2mx_motion_preview PUBLIC t2mx_plot t2mx_motion)
t2mx_warnings(t2mx_motion_preview)
