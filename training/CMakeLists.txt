# training/: host tools (data pipeline, models, t2mx-train). Built only without
# T2MX_RUNTIME_ONLY. Each component folder is added when it has a CMakeLists.txt.
foreach(component data models cli)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${component}/CMakeLists.txt)
    add_subdirectory(${component})
  endif()
endforeach()
