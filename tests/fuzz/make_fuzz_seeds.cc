// Writes the seed corpus of every fuzz target, made by the project's own writers, into
// OUT/<target>/: a tiny model, small rigs, sentences and merge lists, npy arrays, npz motion
// archives (stored and deflated), BVH files (ours and Mixamo-style), a packed dataset, and the
// training configurations. (torch.save seeds are small committed files: tests/fuzz/seeds/.)
// Run at build time: `make_fuzz_seeds OUT`.
#include <sys/stat.h>

#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "converter/model_writer/example_model.h"
#include "converter/model_writer/model_serializer.h"
#include "runtime/export/bvh.h"
#include "runtime/export/npy.h"
#include "runtime/export/npz.h"
#include "runtime/export/smplx_motion_files.h"
#include "runtime/rig/rig_builder.h"
#include "tests/data/data_fixtures.h"
#include "tests/export/fixtures.h"
#include "tests/motion/motion_fixtures.h"
#include "tests/rig/random_rig.h"
#include "training/data/packed/packed_writer.h"
#include "training/models/model_config.h"

namespace t2mx {
namespace {

std::string g_out;
int g_failures = 0;

void fail(const std::string& what, const char* message) {
  std::fprintf(stderr, "make_fuzz_seeds: %s: %s\n", what.c_str(), message);
  ++g_failures;
}

void put(const std::string& target, const std::string& name, const void* data, std::size_t size) {
  const std::string folder = g_out + "/" + target;
  ::mkdir(g_out.c_str(), 0755);
  ::mkdir(folder.c_str(), 0755);
  const std::string path = folder + "/" + name;
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f == nullptr || (size != 0 && std::fwrite(data, 1, size, f) != size)) {
    fail(path, "cannot write");
  }
  if (f != nullptr) std::fclose(f);
}

void put(const std::string& target, const std::string& name, const std::vector<std::uint8_t>& b) {
  put(target, name, b.data(), b.size());
}

void put_text(const std::string& target, const std::string& name, const std::string& text) {
  put(target, name, text.data(), text.size());
}

void model_seeds() {
  // The tiny example cut down further (width 8, one block each, 8 codes, 4 merges): every module
  // of the schema in a few tens of KB, so the fuzzer runs thousands of inputs a second.
  converter::ExampleConfig micro = converter::example_config("tiny");
  micro.name = "micro";
  micro.text_width = micro.text_embed_dim = 8;
  micro.text_layers = 1;
  micro.text_heads = 2;
  micro.text_merges = 4;
  micro.gpt_embed_dim = 8;
  micro.gpt_heads = 2;
  micro.gpt_base_layers = micro.gpt_branch_layers = 1;
  micro.codebook_size = 8;
  micro.code_dim = 4;
  micro.decoder_width = 4;
  micro.depth = 1;
  micro.max_tokens = 16;
  put("model", "micro.t2mx", converter::serialize_model(*converter::make_example_model(micro, 1)));
  put("model", "tiny.t2mx",
      converter::serialize_model(
          *converter::make_example_model(converter::example_config("tiny"), 1)));
}

void rig_seeds() {
  rig::testing::RandomRigOptions options;
  options.num_vertices = 40;
  options.num_shape = 3;
  options.num_expression = 2;
  put("rig", "random_fp32.t2mxrig",
      rig::build_rig_file(rig::testing::make_random_rig(options).source));
  options.correctives_fp16 = true;
  options.seed = 3;
  put("rig", "random_fp16.t2mxrig",
      rig::build_rig_file(rig::testing::make_random_rig(options).source));
  options.with_correctives = false;
  options.num_expression = 0;
  put("rig", "random_plain.t2mxrig",
      rig::build_rig_file(rig::testing::make_random_rig(options).source));
}

void tokenizer_seeds() {
  // Byte 0 even: a text for CLIP's merges; odd: a merge list.
  const char* const texts[] = {
      "a man picks up something with a horrified face",
      "Someone WAVES happily &amp; then sits down... 3 times!",
      "la personne marche vers l'avant, puis s'arr\xC3\xAAte \xF0\x9F\x98\x80",
      "\xE4\xBA\xBA\xE3\x81\x8C\xE6\xAD\xA9\xE3\x81\x8F  \t\n bad \xC3\x28 utf8 \xED\xA0\x80",
  };
  int n = 0;
  for (const char* t : texts)
    put_text("tokenizer", "text" + std::to_string(n++), std::string(1, '\0') + t);
  put_text("tokenizer", "merges",
           std::string(1, '\1') +
               "#version: 0.2\nt h\nth e</w>\na n\nw a\nwa l\nwal k</w>\n"
               "\xC4\xA0 a\n");
}

void npy_seeds() {
  using namespace exporter;
  const NpyArray arrays[] = {
      make_float32_array({3, 4}, std::vector<float>(12, 0.5f)),
      make_float64_array({2, 2, 2}, {1, 2, 3, 4, 5, 6, 7, 8}),
      make_int64_array({5}, {1, -2, 3, -4, 5}),
      make_int32_array({}, {7}),
      make_string_scalar("neutral \xC3\xA9"),
  };
  int n = 0;
  for (const NpyArray& a : arrays) {
    Result<std::vector<std::uint8_t>> bytes = serialize_npy(a);
    if (!bytes.ok()) {
      fail("npy", bytes.status().message());
      continue;
    }
    put("npy", "array" + std::to_string(n++) + ".npy", *bytes);
  }
  NpyWriteOptions fortran;
  fortran.fortran_order = true;
  Result<std::vector<std::uint8_t>> f = serialize_npy(arrays[1], fortran);
  if (f.ok()) put("npy", "fortran.npy", *f);
  // A big-endian header numpy writes on such machines: our writer makes only little-endian.
  std::string be = "\x93NUMPY\x01";
  be += '\0';
  std::string header = "{'descr': '>f4', 'fortran_order': False, 'shape': (2,), }";
  header.append((64 - (10 + header.size() + 1) % 64) % 64, ' ');
  header += '\n';
  be += static_cast<char>(header.size());
  be += '\0';
  be += header;
  be += std::string("\x3f\x80\x00\x00\x40\x00\x00\x00", 8);
  put_text("npy", "big_endian.npy", be);
  Result<std::vector<std::uint8_t>> motionx =
      make_motionx_npy(data::testing::whole_body_motion(4, 30.0f, 1)).ok()
          ? serialize_npy(make_motionx_npy(data::testing::whole_body_motion(4, 30.0f, 1)).value())
          : Result<std::vector<std::uint8_t>>(Status::error(StatusCode::kInternal, "motionx"));
  if (motionx.ok()) put("npy", "motionx.npy", *motionx);
}

void npz_seeds() {
  using namespace exporter;
  const motion::SmplxSequence s = data::testing::whole_body_motion(3, 30.0f, 2);
  const float pelvis[3] = {0.0f, 0.9f, 0.0f};
  Result<NpzArchive> amass = make_amass_npz(s, "neutral", pelvis);
  Result<NpzArchive> ours = make_t2mx_motion_npz(s);
  if (!amass.ok() || !ours.ok()) {
    fail("npz", "cannot make the motion archives");
    return;
  }
  const std::pair<const char*, const NpzArchive*> archives[] = {{"amass", &*amass},
                                                                {"t2mx", &*ours}};
  for (const auto& [name, archive] : archives) {
    for (NpzCompression c : {NpzCompression::kStored, NpzCompression::kDeflate}) {
      Result<std::vector<std::uint8_t>> bytes = serialize_npz(*archive, c);
      if (!bytes.ok()) {
        fail("npz", bytes.status().message());
        continue;
      }
      put("npz",
          std::string(name) + (c == NpzCompression::kStored ? "_stored" : "_deflate") + ".npz",
          *bytes);
    }
  }
}

void bvh_seeds() {
  using namespace exporter;
  const ExportSkeleton skeleton = testing::smplx_like_skeleton();
  Result<BvhMotion> ours = make_bvh_motion(skeleton, testing::random_animation(skeleton, 3));
  if (ours.ok()) put_text("bvh", "smplx.bvh", serialize_bvh(*ours, 4));
  const BvhMotion mixamo =
      data::testing::mixamo_bvh(motion::testing::make_test_skeleton(), 3, 30.0f, 0.2f, 4);
  put_text("bvh", "mixamo.bvh", serialize_bvh(mixamo, 3));
  put_text("bvh", "tiny.bvh",
           "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition "
           "Zrotation Xrotation Yrotation\n  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 "
           "Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 5 0\n    }\n  "
           "}\n}\nMOTION\nFrames: 2\nFrame Time: 0.0333333\n0 90 0 0 0 0 10 0 0\n1 90 0 5 0 0 "
           "10 20 0\n");
}

void packed_seeds() {
  const motion::Skeleton canonical = motion::testing::make_test_skeleton();
  const std::string path = g_out + "/packed.t2mxdata";
  Result<std::unique_ptr<data::PackedDatasetWriter>> writer =
      data::PackedDatasetWriter::create(path, &canonical);
  if (!writer.ok()) {
    fail("packed", writer.status().message());
    return;
  }
  for (int i = 0; i < 2; ++i) {
    data::MotionSample sample;
    sample.id = "sample" + std::to_string(i);
    sample.source = "fuzz";
    sample.texts = {"a person waves", "someone smiles"};
    sample.modalities.body = true;
    sample.modalities.hand = i == 0;
    sample.modalities.face = true;
    sample.smplx = data::testing::whole_body_motion(6, 30.0f, 5 + i);
    sample.labels.push_back({data::LabelTrack::kBodyAction, "wave", 0, 4});
    const Status added = (*writer)->add(sample);
    if (!added.is_ok()) fail("packed", added.message());
  }
  const Status finished = (*writer)->finish(1);
  if (!finished.is_ok()) {
    fail("packed", finished.message());
    return;
  }
  std::FILE* f = std::fopen(path.c_str(), "rb");
  std::vector<std::uint8_t> bytes;
  if (f != nullptr) {
    std::uint8_t buffer[4096];
    std::size_t n;
    while ((n = std::fread(buffer, 1, sizeof buffer, f)) > 0)
      bytes.insert(bytes.end(), buffer, buffer + n);
    std::fclose(f);
  }
  std::remove(path.c_str());
  put("packed_dataset", "two_samples.t2mxdata", bytes);
}

void config_seeds() {
  put_text("config", "small.cfg", models::config_to_text(models::small_config()));
  put_text("config", "paper.cfg", models::config_to_text(models::paper_config()));
  put_text("config", "humanml3d.cfg", models::config_to_text(models::humanml3d_config()));
  put_text("config", "partial.cfg", "# a comment\n\ngpt.embed_dim=256\ntext.width=128\n");
}

}  // namespace
}  // namespace t2mx

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: make_fuzz_seeds OUT_DIR\n");
    return 2;
  }
  t2mx::g_out = argv[1];
  // Every target's folder exists, also for targets whose seeds are all committed files.
  ::mkdir(argv[1], 0755);
  for (const char* target : {"model", "rig", "tokenizer", "npy", "npz", "bvh", "packed_dataset",
                             "torch_save", "config"}) {
    ::mkdir((t2mx::g_out + "/" + target).c_str(), 0755);
  }
  t2mx::model_seeds();
  t2mx::rig_seeds();
  t2mx::tokenizer_seeds();
  t2mx::npy_seeds();
  t2mx::npz_seeds();
  t2mx::bvh_seeds();
  t2mx::packed_seeds();
  t2mx::config_seeds();
  return t2mx::g_failures == 0 ? 0 : 1;
}
