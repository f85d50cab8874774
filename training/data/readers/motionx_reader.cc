// Motion-X 322-dim reader (see motionx_reader.h): the layout is runtime/export's
// motionx_from_npy; this adds the sample's texts, source and modalities.
#include "training/data/readers/motionx_reader.h"

#include "runtime/export/npy.h"
#include "runtime/export/smplx_motion_files.h"
#include "training/data/readers/modality_detection.h"

namespace t2mx::data {

Status read_motionx_file(const std::string& path, const std::string& id,
                         const std::vector<std::string>& texts, const ReaderContext& context,
                         std::vector<MotionSample>* out) {
  T2MX_ASSIGN_OR_RETURN(exporter::NpyArray array, exporter::read_npy_file(path.c_str()));
  return read_motionx_array(array, path, id, texts, context, out);
}

Status read_motionx_array(const exporter::NpyArray& array, const std::string& path,
                          const std::string& id, const std::vector<std::string>& texts,
                          const ReaderContext& context, std::vector<MotionSample>* out) {
  T2MX_ASSIGN_OR_RETURN(motion::SmplxSequence sequence,
                        exporter::motionx_from_npy(array, path.c_str()));
  if (sequence.frames.size() < 2) {
    return Status::error(StatusCode::kInvalidFile, "%s: %zu frames, need at least 2", path.c_str(),
                         sequence.frames.size());
  }
  MotionSample sample;
  sample.id = id;
  sample.source = context.source;
  sample.quality = context.quality;
  sample.texts = texts;
  sample.smplx = std::move(sequence);
  sample.modalities = detect_moving_modalities(sample.smplx);
  sample.modalities.body = true;  // Motion-X always captures the body
  out->push_back(std::move(sample));
  return Status::ok();
}

}  // namespace t2mx::data
