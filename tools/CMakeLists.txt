# tools: the `t2mx` command-line program (inspect; later generate, export, profile), the
# subcommand table it shares with t2mx-convert, and the plotting library (host builds only).
add_subdirectory(cli)
add_subdirectory(plot)
add_subdirectory(t2mx)
