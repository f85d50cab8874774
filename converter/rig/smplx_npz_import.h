// Importing the licensed SMPL-X model file (SMPLX_NEUTRAL.npz / _MALE / _FEMALE, from
// https://smpl-x.is.tue.mpg.de, not redistributable) into a .t2mxrig. Reads the keys and
// shapes REFERENCE.md lists: v_template (V,3), shapedirs (V,3,400 = 300 shape + 100
// expression; SMPL-X v1.0 files have 20 = 10 + 10), posedirs (V,3,486), J_regressor (55,V),
// weights (V,55), kintree_table (2,55), f (F,3). float32 or float64, C or Fortran order
// (runtime/export's npz reader hands back C order); other keys, pickled object entries
// included, are skipped with a note. Each missing key or wrong shape is an error naming the key.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "runtime/export/npz.h"
#include "runtime/rig/rig_builder.h"

namespace t2mx::converter {

struct SmplxImportOptions {
  // How many shape (betas) and expression components to keep; more than the file has keeps all.
  std::uint32_t max_betas = 300;
  std::uint32_t max_expression = 100;
  // Store the pose correctives as binary16 (half the bytes a frame reads).
  bool posedirs_fp16 = true;
  // Drop (joint, vertex) corrective blocks whose largest |value| is at most this (metres per
  // unit rotation-matrix entry); 0 keeps every non-zero block (lossless apart from fp16).
  float posedirs_drop_threshold = 0.0f;
  // Recorded in the rig's name and provenance (e.g. the input file name).
  std::string source_name = "SMPLX_NEUTRAL.npz";
};

// The keys import_smplx_npz reads: pass them as NpzReadOptions::keys so that no other member
// is inflated.
std::vector<std::string> smplx_model_keys();

// Converts an SMPL-X archive. `notes` (may be null) receives one line per skipped key.
// Errors: kInvalidFile naming the key ("key 'posedirs' is missing", "key 'weights' has shape
// (10475, 54), expected (10475, 55)", non-finite values, a kinematic tree that is not SMPL-X's).
Result<rig::RigSource> import_smplx_npz(const exporter::NpzArchive& archive,
                                        const SmplxImportOptions& options,
                                        std::vector<std::string>* notes);

}  // namespace t2mx::converter
