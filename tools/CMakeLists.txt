# tools: the `t2mx` command-line program (inspect; later generate, export, profile) and the
# subcommand table it shares with t2mx-convert.
add_subdirectory(cli)
add_subdirectory(t2mx)
