// The `t2mx-convert rig` and `standin-rig` commands end to end (host builds only: the test runs
// the converter program): a test-written SMPL-X npz converts to a rig the runtime loads; a
// corrupt one fails with exit status 1 and a message naming the key; bad usage exits 2.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <cstdio>
#include <filesystem>
#include <string>

#include "runtime/export/npz.h"
#include "runtime/rig/rig.h"
#include "tests/export/host_programs.h"
#include "tests/rig/random_rig.h"
#include "tests/support/scratch_files.h"

namespace t2mx::rig {
namespace {

struct CommandRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

CommandRun run_converter(const std::string& arguments) {
  CommandRun run;
  const std::string command = std::string(T2MX_CONVERT_PROGRAM) + " " + arguments + " 2>&1";
  std::FILE* pipe = popen(command.c_str(), "r");
  if (pipe == nullptr) return run;
  char buffer[512];
  while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) run.output += buffer;
  const int status = pclose(pipe);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

// A small SMPL-X-shaped archive (real keys and ranks; 60 vertices).
exporter::NpzArchive small_smplx_archive() {
  testing::RandomRigOptions options;
  options.num_vertices = 60;
  options.num_shape = 300;
  options.num_expression = 100;
  const testing::RandomRig random = testing::make_random_rig(options);
  const testing::DenseRig& d = random.dense;
  auto floats = [](const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); };
  exporter::NpzArchive archive;
  archive.set("v_template", exporter::make_float64_array({60, 3}, d.template_vertices));
  archive.set("shapedirs", exporter::make_float32_array({60, 3, 400}, floats(d.shapedirs)));
  archive.set("posedirs", exporter::make_float32_array({60, 3, 486}, floats(d.posedirs)));
  archive.set("J_regressor", exporter::make_float32_array({55, 60}, floats(d.joint_regressor)));
  archive.set("weights", exporter::make_float32_array({60, 55}, floats(d.weights)));
  std::vector<std::int64_t> tree(110);
  for (int j = 0; j < 55; ++j) {
    tree[j] = j == 0 ? -1 : motion::kSmplxParents[j];
    tree[55 + j] = j;
  }
  archive.set("kintree_table", exporter::make_int64_array({2, 55}, tree));
  archive.set("f", exporter::make_int32_array({1, 3}, {0, 1, 2}));
  return archive;
}

TEST(ConvertCommand, RigConvertsAnSmplxArchiveTheRuntimeLoads) {
  const std::string npz = test_support::scratch_path("convert_cli_test.npz");
  const std::string rig = test_support::scratch_path("convert_cli_test.t2mxrig");
  ASSERT_TRUE(exporter::write_npz_file(npz.c_str(), small_smplx_archive(),
                                       exporter::NpzCompression::kDeflate)
                  .is_ok());
  const CommandRun run = run_converter("rig " + npz + " -o " + rig + " --expression 50 --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  EXPECT_NE(run.output.find("\"expression\": 50"), std::string::npos) << run.output;
  Result<Rig> loaded = Rig::open(rig.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->num_vertices(), 60u);
  EXPECT_EQ(loaded->shape().num_components, 300u);
  EXPECT_EQ(loaded->expression().num_components, 50u);
  EXPECT_TRUE(loaded->correctives_are_fp16());
}

TEST(ConvertCommand, RigNamesTheKeyOfACorruptArchive) {
  exporter::NpzArchive archive = small_smplx_archive();
  archive.set("weights", exporter::make_float32_array({60, 54}, std::vector<float>(60 * 54)));
  const std::string npz = test_support::scratch_path("convert_cli_test_bad.npz");
  ASSERT_TRUE(
      exporter::write_npz_file(npz.c_str(), archive, exporter::NpzCompression::kStored).is_ok());
  const CommandRun run =
      run_converter("rig " + npz + " -o " + test_support::scratch_path("bad.t2mxrig"));
  EXPECT_EQ(run.exit_code, 1);
  EXPECT_NE(run.output.find("key 'weights' has shape (60, 54)"), std::string::npos) << run.output;
  EXPECT_EQ(run_converter("rig").exit_code, 2);
  EXPECT_EQ(run_converter("rig " + npz + " -o x --posedirs fp8").exit_code, 2);
  EXPECT_EQ(run_converter("rig --help").exit_code, 0);
}

TEST(ConvertCommand, StandinRigWritesTheShippedRig) {
  const std::string rig = test_support::scratch_path("convert_cli_standin.t2mxrig");
  const CommandRun run = run_converter("standin-rig -o " + rig);
  ASSERT_EQ(run.exit_code, 0) << run.output;
  Result<Rig> loaded = Rig::open(rig.c_str());
  ASSERT_TRUE(loaded.ok()) << loaded.status().message();
  EXPECT_EQ(loaded->expression().num_components, 5u);
}

// Found by adversarial testing: `--json` printed the output path between quotes byte for byte,
// invalid JSON for a name holding a quote or bytes that are not UTF-8.
TEST(ConvertCommand, RigJsonStaysValidForAnUnusualOutputName) {
  const std::string npz = test_support::scratch_path("json_name.npz");
  ASSERT_TRUE(exporter::write_npz_file(npz.c_str(), small_smplx_archive(),
                                       exporter::NpzCompression::kStored)
                  .is_ok());
  const std::string folder = test_support::scratch_folder("json out");
  const std::string rig = folder + "/my \"rig\" \xe9.t2mxrig";
  const CommandRun run = run_converter("rig " + npz + " -o '" + rig + "' --json");
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::size_t json_start = run.output.find("\n{");  // after any notes on stderr
  const std::string json =
      run.output.rfind('{', 0) == 0 ? run.output : run.output.substr(json_start + 1);
  const std::string json_path = test_support::scratch_path("rig.json");
  std::FILE* f = std::fopen(json_path.c_str(), "wb");
  ASSERT_NE(f, nullptr);
  std::fputs(json.c_str(), f);
  std::fclose(f);
  const exporter::testing::CommandResult parsed = exporter::testing::run_debian_python(
      "import json\n"
      "r = json.load(open('" +
      json_path +
      "', encoding='utf-8'))\n"
      "assert r['output'].endswith('/my \"rig\" \\ufffd.t2mxrig'), repr(r['output'])\n"
      "assert r['vertices'] == 60, r\n"
      "print('valid')\n");
  EXPECT_EQ(parsed.exit_code, 0) << parsed.output << run.output;
}

// Found by adversarial testing (for `t2mx export`; the rig commands shared the risk): a write
// that fails half way (here: past a file-size limit, as on a full disk) must leave the
// existing rig as it was, and no temporary.
TEST(ConvertCommand, AFailedRigWriteLeavesTheExistingFile) {
  const std::string npz = test_support::scratch_path("limit.npz");
  ASSERT_TRUE(exporter::write_npz_file(npz.c_str(), small_smplx_archive(),
                                       exporter::NpzCompression::kStored)
                  .is_ok());
  const std::string folder = test_support::scratch_folder("limited");
  const std::string rig = folder + "/old.t2mxrig";
  std::FILE* f = std::fopen(rig.c_str(), "wb");
  std::fputs("the previous rig", f);
  std::fclose(f);
  // The shell ignores SIGXFSZ (so writes past the limit fail with EFBIG) and caps files at
  // 8 x 512 bytes for the converter it runs.
  for (const char* command : {"rig ", "standin-rig"}) {
    SCOPED_TRACE(command);
    const std::string args =
        std::string(command) == "rig " ? "rig " + npz + " -o " + rig : "standin-rig -o " + rig;
    CommandRun run;
    run.exit_code = -1;
    const std::string line =
        "trap '' XFSZ; ulimit -f 8; " + std::string(T2MX_CONVERT_PROGRAM) + " " + args + " 2>&1";
    std::FILE* pipe = popen(line.c_str(), "r");
    ASSERT_NE(pipe, nullptr);
    char buffer[512];
    while (std::fgets(buffer, sizeof buffer, pipe) != nullptr) run.output += buffer;
    const int status = pclose(pipe);
    run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    EXPECT_EQ(run.exit_code, 1) << run.output;
    EXPECT_NE(run.output.find("cannot write '" + rig + "'"), std::string::npos) << run.output;
    f = std::fopen(rig.c_str(), "rb");
    ASSERT_NE(f, nullptr);
    char text[64] = {};
    EXPECT_GT(std::fread(text, 1, sizeof text - 1, f), 0u);
    std::fclose(f);
    EXPECT_STREQ(text, "the previous rig");
  }
  std::size_t files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    EXPECT_EQ(entry.path().filename().string(), "old.t2mxrig");
    ++files;
  }
  EXPECT_EQ(files, 1u);
}

}  // namespace
}  // namespace t2mx::rig
