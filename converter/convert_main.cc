// `t2mx-convert`: makes .t2mx files. One file per subcommand; add one by writing
// <name>_command.cc with `int run_<name>(int argc, char** argv)` in t2mx::converter, declaring
// it below and adding one line to kSubcommands (LibTorch subcommands: list the file only when
// T2MX_RUNTIME_ONLY is off, and guard its table line with T2MX_HAVE_TORCH). No LibTorch
// includes here.
#include <iterator>

#include "tools/cli/subcommand.h"

namespace t2mx::converter {
int run_example(int argc, char** argv);
int run_model(int argc, char** argv);
int run_rig(int argc, char** argv);
int run_standin_rig(int argc, char** argv);
}  // namespace t2mx::converter

namespace {

const t2mx::cli::Subcommand kSubcommands[] = {
#if defined(T2MX_HAVE_TORCH)
    {"model", "convert a trained run folder (t2mx-train, import-t2mgpt) into an int8 .t2mx",
     t2mx::converter::run_model},
#endif
    {"example", "write a complete model with seeded random weights (for demos and tests)",
     t2mx::converter::run_example},
    {"rig", "convert an SMPL-X model file (SMPLX_NEUTRAL.npz) into a .t2mxrig",
     t2mx::converter::run_rig},
    {"standin-rig", "write the license-free stand-in rig (assets/standin.t2mxrig)",
     t2mx::converter::run_standin_rig},
};

}  // namespace

int main(int argc, char** argv) {
  return t2mx::cli::run_subcommands("t2mx-convert", "make .t2mx model and .t2mxrig rig files",
                                    kSubcommands, std::size(kSubcommands), argc, argv);
}
