// `t2mx-convert rig`'s importer on SMPL-X npz archives this test writes with the real keys and
// shapes (few vertices; 400 shape+expression components, 486 pose features, 55 joints): the
// converted rig, driven by the runtime, matches the double-precision reference on the same
// arrays, whether the arrays are float32 or float64, C or Fortran order, stored or deflated,
// written by t2mx or by numpy; a missing key or a wrong shape is an error naming the key.
#include "converter/rig/smplx_npz_import.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "runtime/export/npz.h"
#include "runtime/rig/rig.h"
#include "runtime/rig/rig_driver.h"
#include "tests/rig/random_rig.h"
#include "tests/support/scratch_files.h"

namespace t2mx::rig {
namespace {

using exporter::NpzArchive;

constexpr int kVertices = 90;

testing::RandomRig smplx_sized_random_rig() {
  testing::RandomRigOptions options;
  options.num_vertices = kVertices;
  options.num_shape = 300;
  options.num_expression = 100;
  return testing::make_random_rig(options);
}

std::vector<float> narrow(const std::vector<double>& values) {
  return std::vector<float>(values.begin(), values.end());
}

// The archive SMPL-X ships, with `dense`'s values: float64 for the mesh and blend shapes (as
// SMPLX_NEUTRAL.npz has), float32 for the rest, kintree_table's root parent as uint32 -1.
NpzArchive smplx_archive(const testing::RandomRig& random) {
  const testing::DenseRig& dense = random.dense;
  const std::int64_t V = dense.num_vertices;
  NpzArchive archive;
  archive.set("v_template", exporter::make_float64_array({V, 3}, dense.template_vertices));
  archive.set("shapedirs", exporter::make_float64_array({V, 3, 400}, dense.shapedirs));
  archive.set("posedirs", exporter::make_float32_array({V, 3, 486}, narrow(dense.posedirs)));
  archive.set("J_regressor", exporter::make_float32_array({55, V}, narrow(dense.joint_regressor)));
  archive.set("weights", exporter::make_float32_array({V, 55}, narrow(dense.weights)));
  std::vector<std::int64_t> tree(110);
  for (int j = 0; j < 55; ++j) {
    tree[j] = j == 0 ? 4294967295LL : motion::kSmplxParents[j];
    tree[55 + j] = j;
  }
  archive.set("kintree_table", exporter::make_int64_array({2, 55}, tree));
  std::vector<std::int32_t> faces(random.source.faces.begin(), random.source.faces.end());
  archive.set("f",
              exporter::make_int32_array({static_cast<std::int64_t>(faces.size() / 3), 3}, faces));
  archive.set("hands_meanl", exporter::make_float32_array({45}, std::vector<float>(45, 0.1f)));
  return archive;
}

// Converts `archive`, writes and maps the rig, poses a random frame and compares with the
// reference on `dense`; returns the worst vertex error in metres.
double convert_and_compare(const NpzArchive& archive, const testing::DenseRig& dense, bool fp16) {
  converter::SmplxImportOptions options;
  options.posedirs_fp16 = fp16;
  std::vector<std::string> notes;
  Result<RigSource> source = converter::import_smplx_npz(archive, options, &notes);
  EXPECT_TRUE(source.ok()) << source.status().message();
  if (!source.ok()) return 1e9;
  EXPECT_EQ(source->shape.num_components, 300u);
  EXPECT_EQ(source->expression.num_components, 100u);
  const std::string path = test_support::scratch_path("smplx_import_test.t2mxrig");
  EXPECT_TRUE(write_rig_file(*source, path.c_str()).is_ok());
  Result<Rig> rig = Rig::open(path.c_str());
  EXPECT_TRUE(rig.ok()) << rig.status().message();
  if (!rig.ok()) return 1e9;

  const std::size_t bytes = RigDriver::workspace_bytes(*rig, {});
  std::vector<std::uint64_t> storage(bytes / 8 + 8);
  auto* base = reinterpret_cast<std::uint8_t*>(storage.data());
  base += (64 - reinterpret_cast<std::uintptr_t>(base) % 64) % 64;
  Result<RigDriver> driver = RigDriver::create(*rig, {}, base, bytes);
  EXPECT_TRUE(driver.ok());
  if (!driver.ok()) return 1e9;
  const std::vector<float> betas = testing::random_coefficients(21, 300, 1.0f);
  const std::vector<float> expression = testing::random_coefficients(22, 100, 1.0f);
  const std::vector<float> pose = testing::random_full_pose(23, 1.0f);
  EXPECT_TRUE(driver->set_shape(betas.data(), 300).is_ok());
  RigFrame frame;
  frame.full_pose = pose.data();
  frame.expression = expression.data();
  frame.num_expression = 100;
  RigJoints joints;
  std::vector<float> vertices(RigDriver::vertex_floats(*rig, {}));
  EXPECT_TRUE(driver->pose(frame, &joints, vertices.data(), vertices.size()).is_ok());

  testing::DenseRig reference_rig = dense;
  if (fp16) testing::round_posedirs_to_half(&reference_rig);
  const double origin[3] = {0.0, 0.0, 0.0};
  const testing::ReferenceOutput expected = testing::smplx_reference_forward(
      reference_rig, std::vector<double>(betas.begin(), betas.end()),
      std::vector<double>(expression.begin(), expression.end()),
      std::vector<double>(pose.begin(), pose.end()), origin);
  double worst = 0.0;
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    worst = testing::worse_of(worst, std::fabs(expected.vertices[i] - vertices[i]));
  }
  for (int j = 0; j < 55; ++j) {
    for (int c = 0; c < 3; ++c) {
      worst = testing::worse_of(
          worst, std::fabs(expected.joints[j * 3 + c] - joints.world_positions[j][c]));
    }
  }
  return worst;
}

TEST(SmplxImport, ConvertedRigMatchesTheReferenceOnTheSameArrays) {
  const testing::RandomRig random = smplx_sized_random_rig();
  const NpzArchive archive = smplx_archive(random);
  EXPECT_LT(convert_and_compare(archive, random.dense, /*fp16=*/false), 1e-5);
  EXPECT_LT(convert_and_compare(archive, random.dense, /*fp16=*/true), 1e-5);
}

TEST(SmplxImport, ReadsDeflatedFortranOrderArchivesFromDisk) {
  const testing::RandomRig random = smplx_sized_random_rig();
  const NpzArchive archive = smplx_archive(random);
  const std::string path = test_support::scratch_path("smplx_import_test.npz");
  ASSERT_TRUE(
      exporter::write_npz_file(path.c_str(), archive, exporter::NpzCompression::kDeflate).is_ok());
  Result<NpzArchive> read = exporter::read_npz_file(path.c_str());
  ASSERT_TRUE(read.ok()) << read.status().message();
  EXPECT_LT(convert_and_compare(*read, random.dense, false), 1e-5);
  // Fortran order: the same values stored column-major (the reader hands back C order).
  Result<std::vector<std::uint8_t>> fortran =
      exporter::serialize_npy(*archive.find("shapedirs"), exporter::NpyWriteOptions{true});
  ASSERT_TRUE(fortran.ok());
  Result<exporter::NpyArray> reread =
      exporter::parse_npy(fortran->data(), fortran->size(), "shapedirs");
  ASSERT_TRUE(reread.ok());
  NpzArchive mixed = *read;
  mixed.set("shapedirs", std::move(reread).value());
  EXPECT_LT(convert_and_compare(mixed, random.dense, false), 1e-5);
}

TEST(SmplxImport, ReadsAnArchiveNumpyWroteAndSkipsPickledEntries) {
  if (std::system("/usr/bin/python3 -c 'import numpy' >/dev/null 2>&1") != 0) {
    GTEST_SKIP() << "/usr/bin/python3 has no numpy";
  }
  const testing::RandomRig random = smplx_sized_random_rig();
  const NpzArchive archive = smplx_archive(random);
  // Hand the arrays to numpy, which re-saves them compressed, Fortran-ordered where SMPL-X
  // files are, with a pickled dict like SMPL-X's 'joint2num'.
  const std::string ours = test_support::scratch_path("smplx_import_ours.npz");
  const std::string theirs = test_support::scratch_path("smplx_import_numpy.npz");
  ASSERT_TRUE(
      exporter::write_npz_file(ours.c_str(), archive, exporter::NpzCompression::kStored).is_ok());
  const std::string script =
      "import numpy as np\n"
      "d = dict(np.load('" +
      ours +
      "'))\n"
      "d['posedirs'] = np.asfortranarray(d['posedirs'])\n"
      "d['J_regressor'] = np.asfortranarray(d['J_regressor'].astype(np.float64))\n"
      "d['f'] = d['f'].astype(np.uint32)\n"
      "d['joint2num'] = np.array({'pelvis': 0}, dtype=object)\n"
      "np.savez_compressed('" +
      theirs + "', **d)\n";
  const std::string script_path = test_support::scratch_path("smplx_import_test.py");
  std::FILE* file = std::fopen(script_path.c_str(), "w");
  ASSERT_NE(file, nullptr);
  std::fputs(script.c_str(), file);
  std::fclose(file);
  ASSERT_EQ(std::system(("/usr/bin/python3 " + script_path).c_str()), 0);
  Result<NpzArchive> read = exporter::read_npz_file(theirs.c_str());
  ASSERT_TRUE(read.ok()) << read.status().message();
  std::vector<std::string> notes;
  Result<RigSource> source = converter::import_smplx_npz(*read, {}, &notes);
  ASSERT_TRUE(source.ok()) << source.status().message();
  bool noted_pickle = false;
  for (const std::string& note : notes) noted_pickle |= note.find("joint2num") != std::string::npos;
  EXPECT_TRUE(noted_pickle);
  EXPECT_LT(convert_and_compare(*read, random.dense, false), 1e-5);
}

TEST(SmplxImport, MissingKeysAndWrongShapesNameTheKey) {
  const testing::RandomRig random = smplx_sized_random_rig();
  const NpzArchive valid = smplx_archive(random);
  ASSERT_TRUE(converter::import_smplx_npz(valid, {}, nullptr).ok());
  constexpr std::int64_t V = kVertices;  // a constant: lambdas use it uncaptured
  struct Row {
    const char* name;
    std::function<void(NpzArchive&)> corrupt;
    const char* expected;
  };
  const std::vector<Row> table = {
      {"no posedirs",
       [](NpzArchive& a) {
         for (auto it = a.entries.begin(); it != a.entries.end(); ++it) {
           if (it->name == "posedirs") {
             a.entries.erase(it);
             break;
           }
         }
       },
       "key 'posedirs' is missing"},
      {"weights for 54 joints",
       [](NpzArchive& a) {
         a.set("weights", exporter::make_float32_array({V, 54}, std::vector<float>(V * 54)));
       },
       "key 'weights' has shape (90, 54)"},
      {"regressor for another mesh",
       [](NpzArchive& a) {
         a.set("J_regressor",
               exporter::make_float32_array({55, V + 1}, std::vector<float>(55 * (V + 1))));
       },
       "key 'J_regressor'"},
      {"shapedirs with 30 components",
       [](NpzArchive& a) {
         a.set("shapedirs", exporter::make_float32_array({V, 3, 30}, std::vector<float>(V * 90)));
       },
       "key 'shapedirs' has 30 components"},
      {"posedirs flattened",
       [](NpzArchive& a) {
         a.set("posedirs",
               exporter::make_float32_array({V * 3, 486}, std::vector<float>(V * 3 * 486)));
       },
       "key 'posedirs' has shape"},
      {"template of 2-d points",
       [](NpzArchive& a) {
         a.set("v_template", exporter::make_float32_array({V, 2}, std::vector<float>(V * 2)));
       },
       "key 'v_template'"},
      {"template not finite",
       [](NpzArchive& a) {
         std::vector<float> values(V * 3, 0.5f);
         values[4] = NAN;
         a.set("v_template", exporter::make_float32_array({V, 3}, values));
       },
       "key 'v_template' element 4 is not finite"},
      {"integer weights",
       [](NpzArchive& a) {
         a.set("weights", exporter::make_int32_array({V, 55}, std::vector<std::int32_t>(V * 55)));
       },
       "key 'weights' has dtype int32"},
      {"another kinematic tree",
       [](NpzArchive& a) {
         std::vector<std::int64_t> tree(110);
         for (int j = 0; j < 55; ++j) {
           tree[j] = j == 0 ? -1 : motion::kSmplxParents[j];
           tree[55 + j] = j;
         }
         tree[20] = 16;
         a.set("kintree_table", exporter::make_int64_array({2, 55}, tree));
       },
       "key 'kintree_table' column 20"},
      {"face index out of range",
       [](NpzArchive& a) {
         a.set("f", exporter::make_int32_array({1, 3}, {0, 1, static_cast<std::int32_t>(V)}));
       },
       "key 'f' element 2"},
  };
  for (const Row& row : table) {
    NpzArchive archive = valid;
    row.corrupt(archive);
    Result<RigSource> source = converter::import_smplx_npz(archive, {}, nullptr);
    ASSERT_FALSE(source.ok()) << row.name;
    EXPECT_EQ(source.status().code(), StatusCode::kInvalidFile) << row.name;
    EXPECT_NE(std::string(source.status().message()).find(row.expected), std::string::npos)
        << row.name << ": " << source.status().message();
  }
}

}  // namespace
}  // namespace t2mx::rig
