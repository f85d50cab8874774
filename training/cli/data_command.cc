// `t2mx-train data`: the data subcommands, one file each (data_<name>_command.cc with
// `int run_data_<name>(int argc, char** argv)` in t2mx::train_cli), declared here and listed in
// kDataSubcommands; adding one is one new file and one table line.
#include <iterator>

#include "tools/cli/subcommand.h"

namespace t2mx::train_cli {

int run_data_import(int argc, char** argv);
int run_data_stats(int argc, char** argv);
int run_data_jitter(int argc, char** argv);
int run_data_synth(int argc, char** argv);
int run_data_export(int argc, char** argv);

namespace {

const cli::Subcommand kDataSubcommands[] = {
    {"import", "read a dataset (Motion-X, AMASS, HumanML3D, BVH, face) into a packed file",
     run_data_import},
    {"stats", "Table 2 statistics of a packed dataset (--json too)", run_data_stats},
    {"jitter", "measure jitter before/after the low-pass filter; sweep its cutoff",
     run_data_jitter},
    {"synth", "generate the synthetic partially annotated benchmark", run_data_synth},
    {"export", "write one sample as a motion file (.glb .bvh .npz .npy) or a preview (.png)",
     run_data_export},
};

}  // namespace

int run_data(int argc, char** argv) {
  return cli::run_subcommands("t2mx-train data", "prepare and look at training data",
                              kDataSubcommands, std::size(kDataSubcommands), argc, argv);
}

}  // namespace t2mx::train_cli
