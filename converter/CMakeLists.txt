# converter: t2mx-convert and the model writer library. The writer and the subcommands here
# need no LibTorch (built in every configuration); LibTorch subcommands are added in their
# own files, guarded by NOT T2MX_RUNTIME_ONLY.
add_subdirectory(model_writer)
add_subdirectory(rig)
