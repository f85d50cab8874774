// `t2mx`: the runtime's command-line tool. One file per subcommand; add one by writing
// <name>_command.cc with `int run_<name>(int argc, char** argv)` in t2mx::tools, declaring it
// below and adding one line to kSubcommands (and the file to CMakeLists.txt).
#include <iterator>

#include "tools/cli/subcommand.h"

namespace t2mx::tools {
int run_inspect(int argc, char** argv);
int run_export(int argc, char** argv);
int run_generate(int argc, char** argv);
}  // namespace t2mx::tools

namespace {

const t2mx::cli::Subcommand kSubcommands[] = {
    {"generate", "generate an animated avatar from a sentence (body, hands, face)",
     t2mx::tools::run_generate},
    {"inspect", "verify a .t2mx model and show its modules, tensors and totals",
     t2mx::tools::run_inspect},
    {"export", "convert a SMPL-X motion file to .glb, .bvh, .npz or .npy on a rig",
     t2mx::tools::run_export},
};

}  // namespace

int main(int argc, char** argv) {
  return t2mx::cli::run_subcommands("t2mx", "text to expressive motion, on the device",
                                    kSubcommands, std::size(kSubcommands), argc, argv);
}
