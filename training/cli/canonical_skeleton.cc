// Loading the canonical skeleton from a rig file (see canonical_skeleton.h).
#include "training/cli/canonical_skeleton.h"

#include "runtime/rig/rig.h"

namespace t2mx::train_cli {

const char* default_rig_path() {
  return T2MX_DEFAULT_RIG;
}

Result<motion::Skeleton> load_canonical_skeleton(const std::string& rig_path) {
  Result<rig::Rig> rig = rig::Rig::open(rig_path.c_str());
  if (!rig.ok()) return rig.status().with_context("--rig %s", rig_path.c_str());
  return rig->rest_skeleton();
}

}  // namespace t2mx::train_cli
