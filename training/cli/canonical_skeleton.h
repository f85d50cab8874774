// The canonical skeleton the data commands compute positions on (ARCHITECTURE.md: the rig's
// rest pose with zero shape): read from a .t2mxrig (`--rig PATH`), by default the shipped
// license-free stand-in rig assets/standin.t2mxrig.
#pragma once

#include <string>

#include "runtime/core/result.h"
#include "runtime/motion/skeleton.h"

namespace t2mx::train_cli {

// The default rig path (the source tree's assets/standin.t2mxrig, fixed at build time).
const char* default_rig_path();

// Errors: those of rig::Rig::open, prefixed with "--rig".
Result<motion::Skeleton> load_canonical_skeleton(const std::string& rig_path);

}  // namespace t2mx::train_cli
