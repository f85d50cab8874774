# schemas: the flatbuffers contracts. Headers are generated at build time with the host's
# flatc into <build>/schemas/<name>_generated.h; target t2mx_schema_<name> carries them.
function(t2mx_flatbuffers_schema name)
  set(_fbs ${CMAKE_CURRENT_SOURCE_DIR}/${name}.fbs)
  set(_out ${PROJECT_BINARY_DIR}/schemas/${name}_generated.h)
  add_custom_command(
    OUTPUT ${_out}
    COMMAND ${T2MX_FLATC} --cpp --scoped-enums --gen-object-api -o ${PROJECT_BINARY_DIR}/schemas ${_fbs}
    DEPENDS ${_fbs}
    COMMENT "flatc ${name}.fbs")
  add_custom_target(t2mx_schema_${name}_gen DEPENDS ${_out})
  add_library(t2mx_schema_${name} INTERFACE)
  add_dependencies(t2mx_schema_${name} t2mx_schema_${name}_gen)
  target_link_libraries(t2mx_schema_${name} INTERFACE flatbuffers::flatbuffers)
endfunction()

foreach(schema t2mx_model t2mx_rig)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${schema}.fbs)
    t2mx_flatbuffers_schema(${schema})
  endif()
endforeach()
