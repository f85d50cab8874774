// `t2mx generate "TEXT" -o OUT.glb|.bvh|.npz|.npy [--then "NEXT"]... [options]`: a sentence in,
// an animated avatar out, on the runtime's streaming session (MotionSession) with the bundled
// model by default; `--then` chains sentences through the session's continue, `--preview`
// draws a PNG (host builds with Cairo). A library so tests run it in-process (also under QEMU).
#pragma once

#include <cstdio>
#include <string>
#include <vector>

namespace t2mx::tools {

// Where the bundled model is looked for, in order: beside the executable
// (<dir of /proc/self/exe>/../share/t2mx/models/t2mx-small.t2mx), then the source tree the tool
// was built from (<source>/assets/models/t2mx-small.t2mx).
std::vector<std::string> bundled_model_candidates();

// Runs the subcommand (argv[0] == "generate"). The summary (or --json) goes to `out`, progress
// and errors to `err`. Returns 0 on success, 1 when the model, rig or an output cannot be read
// or written (nothing is left half-written), 2 on a usage error.
int generate_command(int argc, char** argv, std::FILE* out, std::FILE* err);

// generate_command on stdout/stderr: the entry in t2mx's subcommand table.
int run_generate(int argc, char** argv);

}  // namespace t2mx::tools
