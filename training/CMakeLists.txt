# training/: host tools (data pipeline, models, t2mx-train). Built only without
# T2MX_RUNTIME_ONLY; with T2MX_WITH_TORCH off, only the torch-free libraries (each folder
# skips its LibTorch targets). Every component folder with a CMakeLists.txt is added (targets may link
# each other in any order; CMake resolves them at generate time).
file(GLOB _training_components LIST_DIRECTORIES true RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}
     ${CMAKE_CURRENT_SOURCE_DIR}/*)
list(SORT _training_components)
foreach(component ${_training_components})
  if(IS_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}/${component}
     AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
