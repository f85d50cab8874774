# t2mx_cli: the subcommand table shared by t2mx and t2mx-convert.
add_library(t2mx_cli STATIC subcommand.cc)
target_link_libraries(t2mx_cli PUBLIC t2mx_model)
t2mx_warnings(t2mx_cli)
