// The plain inputs every exporter takes: a skeleton (names, parents, rest positions), an
// animation (per-frame parent-relative rotations + root translation) and, for glTF, a
// skinned mesh with morph targets. They are deliberately independent of the rig and
// motion types, so any source can be exported; motion_export.h builds them from an
// SMPL-X sequence and a rig.
//
// Frames and units (ARCHITECTURE.md Conventions): right-handed, Y up, metres, radians;
// rotation matrices 3x3 row-major, column vectors (v' = R v), as runtime/motion/rotation.h.
// Rest pose = every local rotation identity (SMPL-X's convention: joint frames are
// world-aligned at rest).
//
// Host-side owning structs (std::vector); exporters only read them.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/status.h"

namespace t2mx::exporter {

struct ExportSkeleton {
  std::vector<std::string> names;  // one per joint, unique, non-empty, no whitespace
  // parents[j] < j for every j > 0; parents[0] == -1 (exactly one root, joint 0).
  std::vector<int> parents;
  // World rest position of every joint, metres (SMPL-X's J for the rig's shape).
  std::vector<std::array<float, 3>> rest_positions;

  int num_joints() const { return static_cast<int>(names.size()); }
};

struct ExportAnimation {
  float fps = 30.0f;
  int num_frames = 0;
  // (num_frames, num_joints, 9): parent-relative rotation of each joint; joint 0's is its
  // world rotation.
  std::vector<float> local_rotations;
  // (num_frames, 3): SMPL-X transl. The root joint's world position is
  // rest_positions[0] + root_translations[f].
  std::vector<float> root_translations;
};

struct ExportMorphTarget {
  std::string name;
  std::vector<float> deltas;  // (num_vertices, 3) position offsets, metres per unit weight
};

// A mesh bound to the skeleton in its rest pose (linear blend skinning).
struct ExportMesh {
  std::vector<float> positions;        // (num_vertices, 3), rest pose, world, metres
  std::vector<float> normals;          // (num_vertices, 3) unit, or empty: computed from faces
  std::vector<std::uint32_t> indices;  // (num_triangles, 3), counter-clockwise = front
  std::vector<std::uint16_t> joints;   // (num_vertices, 4) joint indices
  std::vector<float> weights;          // (num_vertices, 4), each row sums to 1
  std::vector<ExportMorphTarget> morph_targets;
  // (num_frames, morph_targets.size()) weight of each target per frame; may be empty
  // (then the targets stay at 0, i.e. the neutral face).
  std::vector<float> morph_weights;

  std::size_t num_vertices() const { return positions.size() / 3; }
};

// Checks the skeleton's invariants above; messages name the field and joint.
Status validate_skeleton(const ExportSkeleton& skeleton);
// Checks sizes against the skeleton and that every value is finite.
Status validate_animation(const ExportSkeleton& skeleton, const ExportAnimation& animation);
// Checks sizes, index ranges (vertices, joints) and weight sums (within 1e-3).
Status validate_mesh(const ExportSkeleton& skeleton, const ExportMesh& mesh, int num_frames);

}  // namespace t2mx::exporter
