// `t2mx export MOTION -o OUT.glb|OUT.bvh|OUT.npz|OUT.npy [--rig RIG.t2mxrig]`: converts an
// SMPL-X motion file (t2mx npz, AMASS npz, Motion-X 322-dim npy) into any export format on a
// rig (the stand-in rig by default). A library so tests run it in-process (also under QEMU).
#pragma once

#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "runtime/rig/rig.h"

namespace t2mx::tools {

// Where an asset is looked for, in order: <dir of /proc/self/exe>/../share/t2mx/<share_relative>
// (an installed tool), then `source_path` (the source tree the tool was built from).
std::vector<std::string> asset_candidates(const std::string& share_relative,
                                          const char* source_path);

// `paths` joined by ", ", for messages that list where something was looked for.
std::string comma_joined(const std::vector<std::string>& paths);

// Where the stand-in rig is looked for, in order: beside the executable
// (<dir of /proc/self/exe>/../share/t2mx/standin.t2mxrig), then the source tree the tool was
// built from (<source>/assets/standin.t2mxrig).
std::vector<std::string> standin_rig_candidates();

// The rig used without --rig: $T2MX_RIG when set, else the first standin_rig_candidates()
// entry that exists; empty when none does.
std::string default_rig_path();

// The rig a command poses on: `rig_path` (--rig; may be null), else $T2MX_RIG, else the
// stand-in (default_rig_path()). A rig the user named must load; without one, `required`
// decides whether a missing stand-in is an error. False after saying why on `err`, each line
// prefixed by `command` (e.g. "t2mx export"); true with `rig` empty when none was needed.
bool load_command_rig(const char* command, const char* rig_path, bool required, std::FILE* err,
                      std::optional<rig::Rig>* rig);

// Runs the subcommand (argv[0] == "export"). Normal output goes to `out`, errors to `err`.
// Returns 0 on success, 1 when an input is bad or unreadable or the output cannot be written,
// 2 on a usage error.
int export_command(int argc, char** argv, std::FILE* out, std::FILE* err);

// export_command on stdout/stderr: the entry in t2mx's subcommand table.
int run_export(int argc, char** argv);

}  // namespace t2mx::tools
