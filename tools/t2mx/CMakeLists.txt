# t2mx: command-line tool over the runtime. The report code is a library so tests call it
# in-process (also under QEMU); main.cc is only the subcommand table.
add_library(t2mx_model_report STATIC model_report.cc)
target_link_libraries(t2mx_model_report PUBLIC t2mx_model)
t2mx_warnings(t2mx_model_report)

add_executable(t2mx
  main.cc
  inspect_command.cc)
target_link_libraries(t2mx PRIVATE t2mx_cli t2mx_model_report)
t2mx_warnings(t2mx)
