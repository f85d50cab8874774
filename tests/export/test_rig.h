// A small but complete .t2mxrig for the export tests: two vertices per SMPL-X joint (at
// `skeleton`'s rest positions), a one-to-one joint regressor, skin weights to the joint and its
// parent (vertex 1 has five influences, so the 4-largest rule matters), one triangle per
// bone, 2 shape components and 3 named expression components on the head and jaw vertices.
#pragma once

#include <string>

#include "runtime/export/export_inputs.h"
#include "runtime/rig/rig_builder.h"

namespace t2mx::exporter::testing {

rig::RigSource test_rig_source(const ExportSkeleton& skeleton);
// Writes test_rig_source(skeleton) to `path` (through the rig loader's self-check).
Status write_test_rig(const ExportSkeleton& skeleton, const std::string& path);

}  // namespace t2mx::exporter::testing
