# runtime/capi: libt2mx (libt2mx.a), the C API (runtime/include/t2mx/t2mx.h) over the runtime
# components. The target is t2mx_runtime (the name `t2mx` is the command-line tool in tools/);
# its file is libt2mx. It carries only what a headset runs: the model reader, kernels, text
# encoder, GPT, VQ decoders, motion assembly, session and rig driver. The host side (file
# exporters, the rig builder, zip and gzip readers) is t2mx_host, for tools and tests.
add_library(t2mx_runtime STATIC
  capi_status.cc
  model_capi.cc
  rig_capi.cc
  session_capi.cc
  thread_pool_capi.cc)
set_target_properties(t2mx_runtime PROPERTIES OUTPUT_NAME t2mx)
target_link_libraries(t2mx_runtime PUBLIC
  t2mx_session t2mx_gpt t2mx_vq t2mx_motion t2mx_rig t2mx_text t2mx_kernels t2mx_arena
  t2mx_model t2mx_platform t2mx_core)
t2mx_runtime_library(t2mx_runtime)

# The host library: what tools and tests add to the device one.
add_library(t2mx_host INTERFACE)
target_link_libraries(t2mx_host INTERFACE t2mx_runtime t2mx_export t2mx_export_rig
                                          t2mx_rig_builder t2mx_zip_archive)
if(TARGET t2mx_text_file)
  target_link_libraries(t2mx_host INTERFACE t2mx_text_file)
endif()

# The device library must not pull in host code: walk what linking t2mx_runtime brings and fail
# the configure if a host-only library is in it.
function(t2mx_collect_link_closure target out)
  set(seen ${${out}})
  get_target_property(deps ${target} INTERFACE_LINK_LIBRARIES)
  if(NOT deps)
    return()
  endif()
  foreach(dep IN LISTS deps)
    string(REGEX REPLACE "^\\$<LINK_ONLY:(.*)>$" "\\1" dep "${dep}")
    if(dep IN_LIST seen OR dep MATCHES "^\\$<")
      continue()
    endif()
    list(APPEND seen ${dep})
    if(TARGET ${dep})
      t2mx_collect_link_closure(${dep} seen)
    endif()
  endforeach()
  set(${out} ${seen} PARENT_SCOPE)
endfunction()
set(_device_closure "")
t2mx_collect_link_closure(t2mx_runtime _device_closure)
foreach(host_only t2mx_export t2mx_export_rig t2mx_rig_builder t2mx_zip_archive t2mx_text_file
                  ZLIB::ZLIB torch)
  if(host_only IN_LIST _device_closure)
    message(FATAL_ERROR "libt2mx (t2mx_runtime) links the host-only ${host_only}")
  endif()
endforeach()
