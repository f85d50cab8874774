// Motion-X 322-dim reader (see motionx_reader.h): the layout is runtime/export's
// motionx_from_npy; this adds the sample's texts, source and modalities.
#include "training/data/readers/motionx_reader.h"

#include <utility>

#include "runtime/export/npy.h"
#include "runtime/export/smplx_motion_files.h"
#include "training/data/readers/smplx_sample.h"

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
  // Motion-X always captures the body.
  return append_smplx_sample(std::move(sequence), path, id, texts, context, out);
}

}  // namespace t2mx::data
