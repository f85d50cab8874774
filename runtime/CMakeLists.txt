# runtime: the on-device library (no LibTorch). One static library per component folder,
# all gathered into libt2mx.
add_library(t2mx_core STATIC core/sha256.cc core/status.cc)
t2mx_runtime_library(t2mx_core)

foreach(component model arena kernels text motion rig export gpt vq session capi)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
