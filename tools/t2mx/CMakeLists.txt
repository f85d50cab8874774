# t2mx: command-line tool over the runtime. The report code is a library so tests call it
# in-process (also under QEMU); main.cc is only the subcommand table.
add_library(t2mx_model_report STATIC model_report.cc)
target_link_libraries(t2mx_model_report PUBLIC t2mx_model PRIVATE t2mx_export)
t2mx_warnings(t2mx_model_report)

# t2mx export (a library so tests run it in-process).
add_library(t2mx_export_command STATIC export_command.cc)
target_link_libraries(t2mx_export_command PUBLIC t2mx_export_rig)
target_compile_definitions(t2mx_export_command PRIVATE
  T2MX_STANDIN_RIG_PATH="${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
t2mx_warnings(t2mx_export_command)

# t2mx generate (a library so tests run it in-process); --preview where Cairo is (host builds).
add_library(t2mx_generate_command STATIC generate_command.cc)
target_link_libraries(t2mx_generate_command PUBLIC t2mx_export_command PRIVATE t2mx_session)
target_compile_definitions(t2mx_generate_command PRIVATE
  T2MX_BUNDLED_MODEL_PATH="${PROJECT_SOURCE_DIR}/assets/models/t2mx-small.t2mx")
if(TARGET t2mx_motion_preview)
  target_link_libraries(t2mx_generate_command PRIVATE t2mx_motion_preview)
  target_compile_definitions(t2mx_generate_command PRIVATE T2MX_HAVE_PREVIEW=1)
else()
  target_compile_definitions(t2mx_generate_command PRIVATE T2MX_HAVE_PREVIEW=0)
endif()
t2mx_warnings(t2mx_generate_command)

add_executable(t2mx
  main.cc
  inspect_command.cc)
target_link_libraries(t2mx PRIVATE t2mx_cli t2mx_model_report t2mx_export_command
                                   t2mx_generate_command)
t2mx_warnings(t2mx)

# Installed as <prefix>/bin/t2mx with the stand-in rig at <prefix>/share/t2mx/, where
# `t2mx export` looks for it beside the executable.
install(TARGETS t2mx RUNTIME DESTINATION bin)
if(EXISTS "${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig")
  install(FILES "${PROJECT_SOURCE_DIR}/assets/standin.t2mxrig" DESTINATION share/t2mx)
endif()
if(EXISTS "${PROJECT_SOURCE_DIR}/assets/models/t2mx-small.t2mx")
  install(FILES "${PROJECT_SOURCE_DIR}/assets/models/t2mx-small.t2mx"
          DESTINATION share/t2mx/models)
endif()
