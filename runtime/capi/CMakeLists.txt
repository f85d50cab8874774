# runtime/capi: libt2mx (libt2mx.a), the C API (runtime/include/t2mx/t2mx.h) over the runtime
# components. The target is t2mx_runtime (the name `t2mx` is the command-line tool in tools/);
# its file is libt2mx. It links every runtime component library that exists in this tree, so
# the one library carries the whole runtime.
add_library(t2mx_runtime STATIC model_capi.cc)
set_target_properties(t2mx_runtime PROPERTIES OUTPUT_NAME t2mx)
target_link_libraries(t2mx_runtime PUBLIC t2mx_model t2mx_platform t2mx_core)
foreach(component motion arena kernels text rig export gpt vq session)
  if(TARGET t2mx_${component})
    target_link_libraries(t2mx_runtime PUBLIC t2mx_${component})
  endif()
endforeach()
t2mx_runtime_library(t2mx_runtime)
