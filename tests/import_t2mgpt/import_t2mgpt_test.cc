// T2M-GPT checkpoint import: files written by Debian's python3-torch (make_t2mgpt_fixtures.py,
// run once per test binary) with T2M-GPT's module structure and key names are read without
// Python, mapped into our body expert and GPT, and compared with the Python tensors (exactly)
// and Python's forward passes (within 1e-5); broken files give errors naming what is wrong.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <set>
#include <string>
#include <vector>

#include "runtime/export/npy.h"
#include "runtime/export/npz.h"
#include "tests/import_t2mgpt/train_executable.h"
#include "tests/support/scratch_files.h"
#include "training/import_t2mgpt/t2mgpt_import.h"
#include "training/import_t2mgpt/torch_pickle.h"
#include "training/train/checkpoint.h"

namespace t2mx::import_t2mgpt {
namespace {

// Runs the Python fixture script once into a fresh temp folder.
class PythonFixtures : public ::testing::Environment {
 public:
  static std::string dir;
  void SetUp() override {
    dir = test_support::scratch_folder("t2mgpt_fixtures");
    const char* source = std::getenv("T2MX_SOURCE_DIR");
    ASSERT_NE(source, nullptr) << "T2MX_SOURCE_DIR not set";
    const std::string command = std::string("/usr/bin/python3 ") + source +
                                "/tests/import_t2mgpt/make_t2mgpt_fixtures.py " + dir + " > " +
                                dir + "/python.log 2>&1";
    ASSERT_EQ(std::system(command.c_str()), 0)
        << "python3-torch fixture script failed (see " << dir << "/python.log)";
  }
};
std::string PythonFixtures::dir;
const ::testing::Environment* const kFixtures =
    ::testing::AddGlobalTestEnvironment(new PythonFixtures);

std::string fixture(const std::string& name) {
  return PythonFixtures::dir + "/" + name;
}

torch::Tensor from_npy(const exporter::NpyArray& array) {
  std::vector<std::int64_t> shape(array.shape.begin(), array.shape.end());
  if (array.dtype == exporter::DType::kInt64) {
    return torch::from_blob(const_cast<std::uint8_t*>(array.data.data()), shape, torch::kInt64)
        .clone();
  }
  EXPECT_EQ(array.dtype, exporter::DType::kFloat32);
  return torch::from_blob(const_cast<std::uint8_t*>(array.data.data()), shape, torch::kFloat32)
      .clone();
}

torch::Tensor read_npy(const std::string& name) {
  Result<exporter::NpyArray> array = exporter::read_npy_file(fixture(name).c_str());
  EXPECT_TRUE(array.ok()) << array.status().message();
  return from_npy(array.value());
}

// Every parameter and buffer of `module` that T2M-GPT has, compared bit for bit with the
// Python tensor of that name (`prefix` + our name) in the .npz the script wrote.
void expect_values_equal_python(torch::nn::Module& module, const std::string& npz,
                                const std::string& prefix, std::size_t dropped_keys) {
  Result<exporter::NpzArchive> archive = exporter::read_npz_file(fixture(npz).c_str());
  ASSERT_TRUE(archive.ok()) << archive.status().message();
  std::set<std::string> compared;
  auto compare = [&](const torch::OrderedDict<std::string, torch::Tensor>& named) {
    for (const auto& item : named) {
      const exporter::NpyArray* theirs = archive.value().find(prefix + item.key());
      if (theirs == nullptr) continue;  // our extra EMA buffers
      EXPECT_TRUE(torch::equal(item.value(), from_npy(*theirs))) << item.key();
      compared.insert(item.key());
    }
  };
  compare(module.named_parameters(true));
  compare(module.named_buffers(true));
  EXPECT_EQ(compared.size() + dropped_keys, archive.value().entries.size());
}

Result<models::VqVae> import_vq_file(const std::string& name) {
  T2MX_ASSIGN_OR_RETURN(StateDict state, read_torch_state_dict(fixture(name), "net"));
  T2MX_ASSIGN_OR_RETURN(models::VqConfig config,
                        infer_vq_config(state, models::humanml3d_config().body, {}));
  models::VqVae vq(config);
  T2MX_RETURN_IF_ERROR(load_t2mgpt_vq(state, vq.get(), name.c_str()));
  vq->eval();
  return vq;
}

Result<models::MultiIndexGpt> import_gpt_file(const std::string& name) {
  T2MX_ASSIGN_OR_RETURN(StateDict state, read_torch_state_dict(fixture(name), "trans"));
  ArchitectureHints hints;
  hints.gpt_heads = 4;
  T2MX_ASSIGN_OR_RETURN(models::GptConfig config,
                        infer_gpt_config(state, models::humanml3d_config().gpt, hints));
  models::MultiIndexGpt gpt(config);
  T2MX_RETURN_IF_ERROR(load_t2mgpt_gpt(state, gpt.get(), name.c_str()));
  gpt->eval();
  return gpt;
}

float max_abs_difference(const torch::Tensor& a, const torch::Tensor& b) {
  return (a - b).abs().max().item<float>();
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

bool file_exists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0;
}

TEST(T2mGptImport, FullSizeVqImportsWithEveryValueEqualToPythonAndDecodesTheSame) {
  Result<models::VqVae> vq = import_vq_file("vq_full.pth");
  ASSERT_TRUE(vq.ok()) << vq.status().message();
  const models::VqConfig& c = vq.value()->config();
  EXPECT_EQ(c.input_dim, 263);
  EXPECT_EQ(c.width, 512);
  EXPECT_EQ(c.code_dim, 512);
  EXPECT_EQ(c.codebook_size, 512);
  EXPECT_EQ(c.down_t, 2);
  EXPECT_EQ(c.depth, 3);
  expect_values_equal_python(*vq.value(), "vq_full.npz", "vqvae.", 0);
  torch::NoGradGuard no_grad;
  const torch::Tensor decoded = vq.value()->decode(read_npy("vq_full_codes.npy"));
  const torch::Tensor expected = read_npy("vq_full_decoded.npy");
  ASSERT_EQ(decoded.sizes(), expected.sizes());
  EXPECT_LT(max_abs_difference(decoded, expected), 1e-5f);
}

TEST(T2mGptImport, ReducedWidthVqReadsItsDimensionsFromTheShapesAndDecodesTheSame) {
  Result<models::VqVae> vq = import_vq_file("vq_small.pth");
  ASSERT_TRUE(vq.ok()) << vq.status().message();
  const models::VqConfig& c = vq.value()->config();
  EXPECT_EQ(c.input_dim, 263);
  EXPECT_EQ(c.width, 32);
  EXPECT_EQ(c.code_dim, 16);
  EXPECT_EQ(c.codebook_size, 64);
  expect_values_equal_python(*vq.value(), "vq_small.npz", "vqvae.", 0);
  // The EMA state a resumed training run would start from: converged on the imported codebook.
  EXPECT_TRUE(torch::equal(vq.value()->quantizer->code_sum, vq.value()->quantizer->codebook));
  EXPECT_EQ(vq.value()->quantizer->code_count.min().item<float>(), 1.0f);
  torch::NoGradGuard no_grad;
  const torch::Tensor decoded = vq.value()->decode(read_npy("vq_small_codes.npy"));
  const torch::Tensor expected = read_npy("vq_small_decoded.npy");
  ASSERT_EQ(decoded.sizes(), expected.sizes());
  EXPECT_LT(max_abs_difference(decoded, expected), 1e-5f);
}

TEST(T2mGptImport, GptImportsWithEveryValueEqualToPythonAndGivesTheSameLogits) {
  Result<models::MultiIndexGpt> gpt = import_gpt_file("gpt_small.pth");
  ASSERT_TRUE(gpt.ok()) << gpt.status().message();
  const models::GptConfig& c = gpt.value()->config();
  EXPECT_EQ(c.codebook_size, 64);
  EXPECT_EQ(c.embed_dim, 64);
  EXPECT_EQ(c.condition_dim, 512);
  EXPECT_EQ(c.block_size, 51);
  EXPECT_EQ(c.base_layers, 2);
  EXPECT_EQ(c.branch_layers, 2);
  EXPECT_EQ(c.ff_multiplier, 4);
  // Dropped: trans_base.pos_embedding.weight and the 4 causal masks.
  expect_values_equal_python(*gpt.value(), "gpt_small.npz", "", 5);
  torch::NoGradGuard no_grad;
  const models::GptLogits logits =
      gpt.value()->forward(read_npy("gpt_small_clip.npy"), read_npy("gpt_small_tokens.npy"));
  const torch::Tensor expected = read_npy("gpt_small_logits.npy");
  ASSERT_EQ(logits.body.sizes(), expected.sizes());
  EXPECT_LT(max_abs_difference(logits.body, expected), 1e-5f);
}

TEST(T2mGptImport, PlainDictStateDictReadsLikeTheOrderedDict) {
  Result<StateDict> ordered = read_torch_state_dict(fixture("gpt_small.pth"), "trans");
  Result<StateDict> plain = read_torch_state_dict(fixture("gpt_small_plain_dict.pth"), "trans");
  ASSERT_TRUE(ordered.ok()) << ordered.status().message();
  ASSERT_TRUE(plain.ok()) << plain.status().message();
  ASSERT_EQ(ordered.value().size(), plain.value().size());
  for (std::size_t i = 0; i < ordered.value().size(); ++i) {
    EXPECT_EQ(ordered.value()[i].first, plain.value()[i].first);
    EXPECT_TRUE(torch::equal(ordered.value()[i].second, plain.value()[i].second));
  }
}

TEST(T2mGptImport, HalfPrecisionTensorsImportAsTheirExactFloat32Values) {
  Result<StateDict> state = read_torch_state_dict(fixture("vq_small_half.pth"), "net");
  ASSERT_TRUE(state.ok()) << state.status().message();
  EXPECT_EQ(state.value().front().second.scalar_type(), torch::kFloat16);
  Result<models::VqVae> vq = import_vq_file("vq_small_half.pth");
  ASSERT_TRUE(vq.ok()) << vq.status().message();
  expect_values_equal_python(*vq.value(), "vq_small_half.npz", "vqvae.", 0);
}

TEST(T2mGptImport, StridedViewWithStorageOffsetIsReadAsItsValues) {
  Result<models::VqVae> vq = import_vq_file("vq_small_view.pth");
  ASSERT_TRUE(vq.ok()) << vq.status().message();
  expect_values_equal_python(*vq.value(), "vq_small_view.npz", "vqvae.", 0);
}

TEST(T2mGptImport, MissingKeyIsAnErrorNamingTheKey) {
  Result<models::VqVae> vq = import_vq_file("vq_small_missing.pth");
  ASSERT_FALSE(vq.ok());
  EXPECT_EQ(vq.status().code(), StatusCode::kInvalidFile);
  EXPECT_NE(std::string(vq.status().message())
                .find("missing key 'vqvae.decoder.model.2.0.model.1.conv1.bias'"),
            std::string::npos)
      << vq.status().message();
}

TEST(T2mGptImport, MisShapedKeyIsAnErrorNamingTheKeyAndBothShapes) {
  Result<models::VqVae> vq = import_vq_file("vq_small_misshaped.pth");
  ASSERT_FALSE(vq.ok());
  EXPECT_NE(std::string(vq.status().message())
                .find("'vqvae.decoder.model.4.weight' has shape [32, 32, 2], expected [32, 32, 3]"),
            std::string::npos)
      << vq.status().message();
}

TEST(T2mGptImport, UnexpectedKeyIsAnErrorNamingTheKey) {
  Result<models::VqVae> vq = import_vq_file("vq_small_extra.pth");
  ASSERT_FALSE(vq.ok());
  EXPECT_NE(std::string(vq.status().message()).find("unexpected key 'vqvae.quantizer.code_usage'"),
            std::string::npos)
      << vq.status().message();
}

TEST(T2mGptImport, LegacyNonZipFileIsRejectedNamingTheFormat) {
  Result<StateDict> state = read_torch_state_dict(fixture("vq_small_legacy.pth"), "net");
  ASSERT_FALSE(state.ok());
  EXPECT_EQ(state.status().code(), StatusCode::kInvalidFile);
  EXPECT_NE(std::string(state.status().message()).find("legacy (pre-1.6, non-zip) torch.save"),
            std::string::npos)
      << state.status().message();
}

TEST(T2mGptImport, FileOfAnotherFormatIsRejectedAsNotAZip) {
  Result<StateDict> state = read_torch_state_dict(fixture("Mean.npy"), "net");
  ASSERT_FALSE(state.ok());
  EXPECT_NE(std::string(state.status().message()).find("not a zip-format torch.save file"),
            std::string::npos)
      << state.status().message();
}

TEST(T2mGptImport, MissingTopLevelEntryIsNamedWithTheEntriesPresent) {
  Result<StateDict> state = read_torch_state_dict(fixture("gpt_small.pth"), "net");
  ASSERT_FALSE(state.ok());
  EXPECT_NE(
      std::string(state.status().message()).find("no 'net' entry at the top level (has 'trans')"),
      std::string::npos)
      << state.status().message();
}

TEST(T2mGptImport, TruncatedOrDamagedFilesAreErrorsNeverCrashes) {
  std::ifstream in(fixture("vq_small.pth"), std::ios::binary);
  const std::vector<char> bytes((std::istreambuf_iterator<char>(in)), {});
  ASSERT_GT(bytes.size(), 1000u);
  const std::string damaged = fixture("damaged.pth");
  auto write = [&](const std::vector<char>& content) {
    std::ofstream out(damaged, std::ios::binary | std::ios::trunc);
    out.write(content.data(), static_cast<std::streamsize>(content.size()));
  };
  for (std::size_t length :
       {std::size_t{0}, std::size_t{100}, bytes.size() / 2, bytes.size() - 1}) {
    write(std::vector<char>(bytes.begin(), bytes.begin() + static_cast<std::ptrdiff_t>(length)));
    EXPECT_FALSE(read_torch_state_dict(damaged, "net").ok()) << length;
  }
  // Damage inside data.pkl (it starts after the first local header): every outcome must be a
  // clean result or an error.
  std::srand(7);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<char> copy = bytes;
    for (int k = 0; k < 4; ++k) {
      copy[64 + static_cast<std::size_t>(std::rand()) % 14000] = static_cast<char>(std::rand());
    }
    write(copy);
    Result<StateDict> state = read_torch_state_dict(damaged, "net");
    if (state.ok()) {
      EXPECT_FALSE(state.value().empty());
    }
  }
}

TEST(T2mGptImport, UnsupportedPickleOpcodeIsNamedWithItsOffset) {
  // PROTO 2, then INT (text form, never written by torch.save), STOP.
  const std::uint8_t pickle[] = {0x80, 0x02, 'I', '1', '\n', '.'};
  Result<PickleRef> value = unpickle(pickle, sizeof(pickle), "test.pkl");
  ASSERT_FALSE(value.ok());
  EXPECT_EQ(value.status().code(), StatusCode::kUnsupportedVersion);
  EXPECT_NE(std::string(value.status().message()).find("opcode 0x49 ('I')"), std::string::npos)
      << value.status().message();
  EXPECT_NE(std::string(value.status().message()).find("byte 2"), std::string::npos);
}

TEST(T2mGptImport, QuantizedTensorRebuildIsRejectedNamingIt) {
  // {'w': torch._utils._rebuild_qtensor()} in protocol 2.
  const std::string pickle =
      std::string("\x80\x02}X\x01\x00\x00\x00w", 9) + "ctorch._utils\n_rebuild_qtensor\n)Rs.";
  Result<PickleRef> value =
      unpickle(reinterpret_cast<const std::uint8_t*>(pickle.data()), pickle.size(), "test.pkl");
  ASSERT_FALSE(value.ok());
  EXPECT_NE(std::string(value.status().message()).find("torch._utils._rebuild_qtensor"),
            std::string::npos)
      << value.status().message();
}

TEST(T2mGptImport, WrittenCheckpointsAndStatisticsLoadBackExactly) {
  T2mGptImportRequest request;
  request.vq_path = fixture("vq_small.pth");
  request.gpt_path = fixture("gpt_small.pth");
  request.mean_path = fixture("Mean.npy");
  request.std_path = fixture("Std.npy");
  request.out_dir = fixture("imported/run");
  request.hints.gpt_heads = 4;
  Result<T2mGptImportResult> result = import_t2mgpt(request);
  ASSERT_TRUE(result.ok()) << result.status().message();
  EXPECT_TRUE(result.value().warnings.empty());
  EXPECT_EQ(result.value().written.size(), 4u);

  Result<ImportedModels> imported =
      import_t2mgpt_models(request.vq_path, request.gpt_path, request.hints);
  ASSERT_TRUE(imported.ok()) << imported.status().message();
  Result<train::CheckpointMeta> meta = train::read_checkpoint_meta(request.out_dir + "/gpt.ckpt");
  ASSERT_TRUE(meta.ok()) << meta.status().message();
  Result<models::ModelConfig> config = models::config_from_text(meta.value().config_text);
  ASSERT_TRUE(config.ok()) << config.status().message();
  EXPECT_EQ(config.value().name, "humanml3d");
  EXPECT_EQ(config.value().gpt.embed_dim, 64);
  EXPECT_EQ(config.value().body.width, 32);
  EXPECT_EQ(meta.value().notes.at("normalization"), "body_mean.npy body_std.npy");

  models::VqVae vq(config.value().body);
  models::MultiIndexGpt gpt(config.value().gpt);
  train::CheckpointParts vq_parts;
  vq_parts.modules.emplace_back("vq_body", vq.get());
  vq_parts.torch_cpu_generator = false;
  ASSERT_TRUE(train::load_checkpoint(request.out_dir + "/vq_body.ckpt", vq_parts, "vq_body").ok());
  train::CheckpointParts gpt_parts;
  gpt_parts.modules.emplace_back("gpt", gpt.get());
  gpt_parts.torch_cpu_generator = false;
  ASSERT_TRUE(train::load_checkpoint(request.out_dir + "/gpt.ckpt", gpt_parts, "gpt").ok());
  expect_values_equal_python(*vq, "vq_small.npz", "vqvae.", 0);
  expect_values_equal_python(*gpt, "gpt_small.npz", "", 5);

  EXPECT_TRUE(torch::equal(read_npy("imported/run/body_mean.npy"), read_npy("Mean.npy")));
  EXPECT_TRUE(torch::equal(read_npy("imported/run/body_std.npy"), read_npy("Std.npy")));
}

TEST(T2mGptImport, MissingStatisticsGiveAWarningAndNoStatisticsFiles) {
  T2mGptImportRequest request;
  request.vq_path = fixture("vq_small.pth");
  request.gpt_path = fixture("gpt_small.pth");
  request.out_dir = fixture("imported/no_stats");
  request.hints.gpt_heads = 4;
  Result<T2mGptImportResult> result = import_t2mgpt(request);
  ASSERT_TRUE(result.ok()) << result.status().message();
  ASSERT_EQ(result.value().warnings.size(), 1u);
  EXPECT_NE(result.value().warnings[0].find("normalisation statistics NOT written"),
            std::string::npos);
  EXPECT_TRUE(file_exists(request.out_dir + "/gpt.ckpt"));
  EXPECT_FALSE(file_exists(request.out_dir + "/body_mean.npy"));
  Result<train::CheckpointMeta> meta =
      train::read_checkpoint_meta(request.out_dir + "/vq_body.ckpt");
  ASSERT_TRUE(meta.ok()) << meta.status().message();
  EXPECT_EQ(meta.value().notes.at("normalization"), "missing");
}

TEST(T2mGptImport, HeadCountThatDoesNotDivideTheWidthIsRejected) {
  T2mGptImportRequest request;
  request.vq_path = fixture("vq_small.pth");
  request.gpt_path = fixture("gpt_small.pth");
  request.out_dir = fixture("imported/bad_heads");
  request.hints.gpt_heads = 5;
  Result<T2mGptImportResult> result = import_t2mgpt(request);
  ASSERT_FALSE(result.ok());
  EXPECT_NE(std::string(result.status().message()).find("heads 5"), std::string::npos);
}

// ---- the subcommand ----
struct CommandOutput {
  int status = -1;
  std::string out;
  std::string err;
};

CommandOutput run_train(const std::string& args) {
  const std::string out = fixture("cli_out.txt");
  const std::string err = fixture("cli_err.txt");
  const std::string command =
      std::string(train_executable()) + " import-t2mgpt " + args + " >" + out + " 2>" + err;
  const int raw = std::system(command.c_str());
  CommandOutput result;
  result.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  result.out = read_text(out);
  result.err = read_text(err);
  return result;
}

TEST(ImportT2mGptCommand, HelpPrintsUsageAndExitsZero) {
  const CommandOutput result = run_train("--help");
  EXPECT_EQ(result.status, 0);
  EXPECT_NE(result.out.find("usage: t2mx-train import-t2mgpt --vq"), std::string::npos);
  EXPECT_TRUE(result.err.empty());
}

TEST(ImportT2mGptCommand, ImportWithoutStatisticsWarnsOnStderrAndSucceeds) {
  const std::string dir = fixture("cli_run");
  const CommandOutput result = run_train("--vq " + fixture("vq_small.pth") + " --gpt " +
                                         fixture("gpt_small.pth") + " --heads 4 -o " + dir);
  EXPECT_EQ(result.status, 0) << result.err;
  EXPECT_NE(result.err.find("warning: no --mean/--std given"), std::string::npos) << result.err;
  EXPECT_NE(result.out.find("wrote " + dir + "/vq_body.ckpt"), std::string::npos) << result.out;
  EXPECT_TRUE(file_exists(dir + "/gpt.ckpt"));
}

TEST(ImportT2mGptCommand, BadFileExitsOneNamingTheKeyAndUsageErrorsExitTwo) {
  const CommandOutput bad =
      run_train("--vq " + fixture("vq_small_missing.pth") + " --gpt " + fixture("gpt_small.pth") +
                " --heads 4 -o " + fixture("cli_bad"));
  EXPECT_EQ(bad.status, 1);
  EXPECT_NE(bad.err.find("vqvae.decoder.model.2.0.model.1.conv1.bias"), std::string::npos)
      << bad.err;
  EXPECT_EQ(run_train("--vq a.pth -o x").status, 2);
  EXPECT_EQ(run_train("--vq a.pth --gpt b.pth --mean m.npy -o x").status, 2);
  EXPECT_EQ(run_train("--vq a.pth --gpt b.pth --heads zero -o x").status, 2);
}

}  // namespace
}  // namespace t2mx::import_t2mgpt
