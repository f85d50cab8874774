// glTF 2.0 binary (.glb) export: the skeleton as a node tree, an optional skinned mesh
// with morph targets (the expression blend shapes), and one animation with a rotation
// channel per joint, a translation channel on the root and a weights channel for the
// morph targets. Y up, metres, as glTF itself and ARCHITECTURE.md's Conventions say.
//
// Layout of what is written (for readers and tests):
// - nodes 0..J-1 are the joints in skeleton order; node j's rest translation is
//   rest[j] - rest[parent] (the root's is rest[0]), rest rotation identity. Node J is the
//   mesh node (when a mesh is given), a child of the scene, untransformed, as glTF wants
//   skinned meshes to be. The scene's roots are node 0 and node J.
// - skin 0: joints 0..J-1, skeleton 0, inverse bind matrices = translation(-rest[j]).
// - mesh 0 (one triangle primitive): POSITION, NORMAL, JOINTS_0 (unsigned short),
//   WEIGHTS_0, indices (unsigned int), one morph target (POSITION deltas) per
//   ExportMorphTarget; mesh.weights all 0; target names in mesh.extras.targetNames.
// - animation 0: input = frame times f / fps (seconds), LINEAR; sampler j (j < J) rotates
//   node j (quaternions x y z w, sign chosen so consecutive keys take the short way);
//   sampler J translates node 0 (rest[0] + translation); sampler J+1, when the mesh has
//   morph targets and weights, drives node J's "weights".
//
// Host-side: builds the whole file in memory (allocates).
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/export_inputs.h"

namespace t2mx::exporter {

struct GltfOptions {
  std::string mesh_name = "body";
  std::string animation_name = "motion";
};

// Builds the .glb bytes. `mesh` may be null (skeleton and animation only). Errors:
// validate_skeleton / validate_animation / validate_mesh; kOutOfRange when the binary
// chunk would pass 4 GiB or a joint index does not fit 16 bits.
Result<std::vector<std::uint8_t>> make_glb(const ExportSkeleton& skeleton,
                                           const ExportAnimation& animation, const ExportMesh* mesh,
                                           const GltfOptions& options = {});

Status write_glb_file(const char* path, const ExportSkeleton& skeleton,
                      const ExportAnimation& animation, const ExportMesh* mesh,
                      const GltfOptions& options = {});

// Unit vertex normals: area-weighted sums of face normals, (0, 1, 0) where a vertex has no
// non-degenerate face. `positions` (V, 3), `indices` (F, 3).
std::vector<float> compute_vertex_normals(const std::vector<float>& positions,
                                          const std::vector<std::uint32_t>& indices);

}  // namespace t2mx::exporter
