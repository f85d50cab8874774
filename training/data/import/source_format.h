// The dataset formats `t2mx-train data import` reads, their names on the command line
// (`--format motionx|amass|humanml3d|bvh|face`) and how a folder is scanned for them.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "runtime/core/result.h"
#include "training/data/motion_sample.h"
#include "training/data/readers/reader_context.h"

namespace t2mx::data {

enum class SourceFormat {
  kAuto,       // detected per file (see scan_source)
  kMotionX,    // .npy (T, 322)
  kAmass,      // .npz with poses / pose_body
  kHumanMl3d,  // a folder with new_joint_vecs/ and texts/
  kBvh,        // .bvh
  kFace,       // .npz with jaw_pose + expression
};

const char* source_format_name(SourceFormat format);  // "auto", "motionx", ...
// Errors: kInvalidArgument listing the accepted names.
Result<SourceFormat> parse_source_format(const std::string& name);

// One file to read (HumanML3D: one clip name under the root).
struct SourceItem {
  std::string path;  // the motion file
  std::string id;    // sample id: path below the root without extension (HumanML3D: the name)
  SourceFormat format = SourceFormat::kAuto;  // kAuto: decided from the content when read
};

struct SourceScan {
  std::string root;                           // SRC (a folder, or the file's folder)
  SourceFormat format = SourceFormat::kAuto;  // kHumanMl3d for HumanML3D folders
  std::vector<SourceItem> items;              // sorted by path
  std::map<std::string, Split> humanml3d_splits;
  std::string default_source;  // dataset name from the folder (or file's parent folder)
};

// Lists what `src` holds. A folder with new_joint_vecs/ (or `format` kHumanMl3d) is HumanML3D
// (one item per new_joint_vecs/*.npy). Otherwise the folder is walked recursively and every
// .npy, .npz and .bvh file is an item (.txt files are texts, others are ignored); with `format`
// other than kAuto every such file is read as that format. A single file is one item.
// Errors: kNotFound for a missing `src`, kInvalidArgument for a HumanML3D format on a folder
// without new_joint_vecs/.
Result<SourceScan> scan_source(const std::string& src, SourceFormat format);

// Reads one item into samples (at the source's own frame rate; the import resamples). With
// kAuto: .bvh -> BVH; .npz -> t2mx's own SMPL-X motion npz when it has a `format` key, face
// when is_face_archive, else AMASS; .npy -> Motion-X. Texts come from find_text_file (HumanML3D:
// its texts/ folder). Errors name the file and why (the import skips it and goes on).
Status read_source_item(const SourceScan& scan, const SourceItem& item,
                        const ReaderContext& context, std::vector<MotionSample>* out);

}  // namespace t2mx::data
