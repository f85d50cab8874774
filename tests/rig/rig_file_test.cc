// The .t2mxrig loader: a valid file round-trips, and a table of corrupt files (broken buffers
// and broken invariants) is rejected with a Status naming the field at fault.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "runtime/core/half.h"
#include "runtime/rig/rig.h"
#include "runtime/rig/rig_builder.h"
#include "schemas/t2mx_rig_generated.h"
#include "tests/rig/random_rig.h"
#include "tests/support/scratch_files.h"

namespace t2mx::rig {
namespace {

namespace fb = ::t2mx::schema::rig;

RigSource small_source(bool fp16 = false) {
  testing::RandomRigOptions options;
  options.num_vertices = 60;
  options.correctives_fp16 = fp16;
  return testing::make_random_rig(options).source;
}

Status load_status(const std::vector<std::uint8_t>& bytes) {
  testing::AlignedBytes aligned(bytes);
  Result<Rig> rig = Rig::from_bytes(aligned.data(), aligned.size());
  return rig.ok() ? Status::success() : rig.status();
}

TEST(RigFile, ValidFileLoadsWithItsContents) {
  const RigSource source = small_source();
  testing::LoadedRig loaded = testing::load_rig(source);
  ASSERT_NE(loaded.rig, nullptr);
  const Rig& rig = *loaded.rig;
  EXPECT_EQ(rig.num_vertices(), 60u);
  EXPECT_EQ(rig.num_faces(), 20u);
  EXPECT_EQ(rig.shape().num_components, 6u);
  EXPECT_EQ(rig.expression().num_components, 4u);
  EXPECT_NE(rig.expression().vertices, nullptr);  // sparse support: a third of the mesh
  EXPECT_EQ(rig.expression().support_size, 20u);
  EXPECT_EQ(rig.num_joint_correctives(), static_cast<int>(source.correctives.size()));
  EXPECT_EQ(rig.template_vertices()[7], source.template_vertices[7]);
  EXPECT_STREQ(rig.file().name()->c_str(), "random_test_rig");
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(rig.template_vertices()) % 64, 0u);
  EXPECT_EQ(reinterpret_cast<std::uintptr_t>(rig.shape().deltas) % 64, 0u);
}

TEST(RigFile, WrittenFileOpensThroughTheFileMapping) {
  const std::string path = test_support::scratch_path("rig_file_test.t2mxrig");
  ASSERT_TRUE(write_rig_file(small_source(true), path.c_str()).is_ok());
  Result<Rig> rig = Rig::open(path.c_str());
  ASSERT_TRUE(rig.ok()) << rig.status().message();
  EXPECT_TRUE(rig->correctives_are_fp16());
  Result<Rig> missing = Rig::open((path + ".missing").c_str());
  ASSERT_FALSE(missing.ok());
  EXPECT_EQ(missing.status().code(), StatusCode::kNotFound);
}

struct SourceCorruption {
  const char* name;
  std::function<void(RigSource&)> corrupt;
  const char* expected_field;
};

TEST(RigFile, CorruptSourcesAreRejectedWithTheFieldName) {
  const std::vector<SourceCorruption> table = {
      {"template too short", [](RigSource& s) { s.template_vertices.pop_back(); },
       "'template_vertices'"},
      {"template not finite", [](RigSource& s) { s.template_vertices[5] = std::nanf(""); },
       "'template_vertices'"},
      {"zero vertices", [](RigSource& s) { s.num_vertices = 0; }, "'num_vertices'"},
      {"shape deltas short", [](RigSource& s) { s.shape.deltas.resize(10); }, "'shape.deltas'"},
      {"shape names count", [](RigSource& s) { s.shape.component_names = {"height"}; },
       "'shape.component_names'"},
      {"expression support out of range", [](RigSource& s) { s.expression.vertices.back() = 60; },
       "'expression.vertices'"},
      {"expression support unordered",
       [](RigSource& s) { std::swap(s.expression.vertices[0], s.expression.vertices[1]); },
       "'expression.vertices'"},
      {"expression delta infinite", [](RigSource& s) { s.expression.deltas[3] = INFINITY; },
       "'expression.deltas'"},
      {"weights do not sum to one", [](RigSource& s) { s.skin_weights.values[0] += 0.01f; },
       "'skin_weights'"},
      {"negative weight", [](RigSource& s) { s.skin_weights.values[0] = -0.5f; },
       "'skin_weights.values'"},
      {"weight joint out of range", [](RigSource& s) { s.skin_weights.columns[0] = 55; },
       "'skin_weights.columns'"},
      {"weight offsets short", [](RigSource& s) { s.skin_weights.row_offsets.pop_back(); },
       "'skin_weights.row_offsets'"},
      {"weight values short", [](RigSource& s) { s.skin_weights.values.pop_back(); },
       "'skin_weights.values'"},
      {"regressor vertex out of range",
       [](RigSource& s) { s.joint_regressor.columns.back() = 1000; }, "'joint_regressor.columns'"},
      {"regressor row sum", [](RigSource& s) { s.joint_regressor.values[0] += 0.2f; },
       "'joint_regressor'"},
      {"corrective joint zero", [](RigSource& s) { s.correctives[0].joint = 0; },
       "'pose_correctives.joints[0].joint'"},
      {"corrective joints unordered",
       [](RigSource& s) { std::swap(s.correctives[0], s.correctives[1]); },
       "'pose_correctives.joints[1].joint'"},
      {"corrective values short", [](RigSource& s) { s.correctives[1].values.pop_back(); },
       "'pose_correctives.joints[1].values_f32'"},
      {"corrective vertex out of range",
       [](RigSource& s) { s.correctives[2].vertices.back() = 99; },
       "'pose_correctives.joints[2].vertices'"},
      {"corrective not finite", [](RigSource& s) { s.correctives[0].values[4] = std::nanf(""); },
       "'pose_correctives.joints[0].values_f32'"},
      {"fp16 corrective overflows",
       [](RigSource& s) {
         s.correctives_fp16 = true;
         s.correctives[0].values[4] = 1e6f;  // beyond binary16's range: stored as infinity
       },
       "'pose_correctives.joints[0].values_f16'"},
      {"negative drop threshold", [](RigSource& s) { s.corrective_drop_threshold = -1.0f; },
       "'pose_correctives.drop_threshold'"},
      {"face index out of range", [](RigSource& s) { s.faces[4] = 60; }, "'faces'"},
      {"faces not triangles", [](RigSource& s) { s.faces.pop_back(); }, "'faces'"},
      {"joint names count", [](RigSource& s) { s.joint_names = {"pelvis"}; }, "'joint_names'"},
  };
  for (const SourceCorruption& row : table) {
    RigSource source = small_source();
    ASSERT_TRUE(load_status(build_rig_file(source)).is_ok());
    row.corrupt(source);
    const Status status = load_status(build_rig_file(source));
    EXPECT_EQ(status.code(), StatusCode::kInvalidFile) << row.name << ": " << status.message();
    EXPECT_NE(std::string(status.message()).find(row.expected_field), std::string::npos)
        << row.name << ": " << status.message();
  }
}

// Writes `value` into the scalar field at `voffset` of the root table of `bytes` (the builder
// always writes the fields these tests change, so the slot exists).
template <typename T>
void overwrite_root_scalar(std::vector<std::uint8_t>& bytes, flatbuffers::voffset_t voffset,
                           T value) {
  const auto* root = reinterpret_cast<const flatbuffers::Table*>(fb::GetRig(bytes.data()));
  const std::uint8_t* field = root->GetAddressOf(voffset);
  ASSERT_NE(field, nullptr);
  std::memcpy(bytes.data() + (field - bytes.data()), &value, sizeof value);
}

TEST(RigFile, CorruptBuffersAreRejectedWithTheFieldName) {
  const std::vector<std::uint8_t> valid = build_rig_file(small_source());
  struct Row {
    const char* name;
    std::function<void(std::vector<std::uint8_t>&)> corrupt;
    StatusCode code;
    const char* expected;
  };
  const std::vector<Row> table = {
      {"wrong identifier", [](std::vector<std::uint8_t>& b) { b[5] = 'X'; },
       StatusCode::kInvalidFile, "'T2RG'"},
      {"truncated", [](std::vector<std::uint8_t>& b) { b.resize(b.size() / 2); },
       StatusCode::kInvalidFile, "verification failed"},
      {"root offset out of bounds",
       [](std::vector<std::uint8_t>& b) {
         const std::uint32_t far = 0x7FFFFFF0u;
         std::memcpy(b.data(), &far, 4);
       },
       StatusCode::kInvalidFile, "verification failed"},
      {"newer schema version",
       [](std::vector<std::uint8_t>& b) {
         overwrite_root_scalar<std::uint32_t>(b, fb::Rig::VT_SCHEMA_VERSION, 3);
       },
       StatusCode::kUnsupportedVersion, "'schema_version'"},
      {"version 1, before file_size",
       [](std::vector<std::uint8_t>& b) {
         overwrite_root_scalar<std::uint32_t>(b, fb::Rig::VT_SCHEMA_VERSION, 1);
       },
       StatusCode::kUnsupportedVersion, "'schema_version': 1, this runtime reads 2 (convert"},
      // Found by adversarial testing: verified, as a flatbuffer records no size.
      {"bytes appended", [](std::vector<std::uint8_t>& b) { b.insert(b.end(), 16, 0); },
       StatusCode::kInvalidFile, "rig field 'file_size': "},
      {"vertex count disagrees",
       [](std::vector<std::uint8_t>& b) {
         overwrite_root_scalar<std::uint32_t>(b, fb::Rig::VT_NUM_VERTICES, 61);
       },
       StatusCode::kInvalidFile, "'template_vertices'"},
      {"child before parent",
       [](std::vector<std::uint8_t>& b) {
         const auto* parents = fb::GetRig(b.data())->joint_parents();
         b[reinterpret_cast<const std::uint8_t*>(parents->data()) - b.data() + 4] = 9;
       },
       StatusCode::kInvalidFile, "'joint_parents'"},
      {"not the SMPL-X tree",
       [](std::vector<std::uint8_t>& b) {
         const auto* parents = fb::GetRig(b.data())->joint_parents();
         b[reinterpret_cast<const std::uint8_t*>(parents->data()) - b.data() + 20] = 3;
       },
       StatusCode::kInvalidFile, "'joint_parents'"},
  };
  for (const Row& row : table) {
    std::vector<std::uint8_t> bytes = valid;
    row.corrupt(bytes);
    const Status status = load_status(bytes);
    EXPECT_EQ(status.code(), row.code) << row.name << ": " << status.message();
    EXPECT_NE(std::string(status.message()).find(row.expected), std::string::npos)
        << row.name << ": " << status.message();
  }
}

// Found by adversarial testing: a rig cut short inside its trailing padding verified (the
// stand-in rig ends in padding after its name). Every cut of the last 64 bytes is refused now,
// by the flatbuffers Verifier or, where that passes, by file_size.
TEST(RigFile, EveryCutOfTheLastBytesIsRefused) {
  std::vector<std::vector<std::uint8_t>> rigs = {build_rig_file(small_source(false)),
                                                 build_rig_file(small_source(true))};
  RigSource named = small_source(false);
  named.name = "t2mx_standin";  // 12 bytes + NUL: 3 bytes of padding end the file
  rigs.push_back(build_rig_file(named));
  int caught_by_file_size = 0;
  for (const std::vector<std::uint8_t>& valid : rigs) {
    for (std::size_t cut = 1; cut <= 64; ++cut) {
      const std::vector<std::uint8_t> bytes(valid.begin(), valid.end() - static_cast<long>(cut));
      const Status status = load_status(bytes);
      ASSERT_EQ(status.code(), StatusCode::kInvalidFile) << cut << ": " << status.message();
      caught_by_file_size += std::string(status.message()).find("'file_size'") != std::string::npos;
    }
  }
  EXPECT_EQ(caught_by_file_size, 3);  // the named rig's three padding bytes
}

TEST(RigFile, MisalignedArraysAreRejected) {
  const std::vector<std::uint8_t> bytes = build_rig_file(small_source());
  // The loader refuses a misaligned base outright...
  testing::AlignedBytes shifted(bytes, 4);
  Result<Rig> rig = Rig::from_bytes(shifted.data(), shifted.size());
  ASSERT_FALSE(rig.ok());
  EXPECT_EQ(rig.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(rig.status().message()).find("'data'"), std::string::npos);
  // ...and the invariant check names the first big array that is off its 64-byte boundary.
  flatbuffers::Verifier verifier(shifted.data(), shifted.size());
  ASSERT_TRUE(fb::VerifyRigBuffer(verifier));
  const Status status = check_rig_invariants(*fb::GetRig(shifted.data()));
  EXPECT_EQ(status.code(), StatusCode::kInvalidFile);
  EXPECT_NE(std::string(status.message()).find("'template_vertices': data not aligned"),
            std::string::npos)
      << status.message();
}

TEST(RigFile, WriterRefusesToWriteAnInvalidRig) {
  RigSource source = small_source();
  source.skin_weights.values[3] = 2.0f;
  const std::string path = test_support::scratch_path("rig_file_test_invalid.t2mxrig");
  const Status status = write_rig_file(source, path.c_str());
  EXPECT_EQ(status.code(), StatusCode::kInvalidFile);
  EXPECT_FALSE(Rig::open(path.c_str()).ok());
}

TEST(Half, EveryHalfSurvivesTheRoundTripThroughFloat) {
  for (std::uint32_t bits = 0; bits < 0x10000u; ++bits) {
    const auto half = static_cast<std::uint16_t>(bits);
    const float value = half_to_float(half);
    const bool is_nan = (bits & 0x7C00u) == 0x7C00u && (bits & 0x3FFu) != 0;
    if (is_nan) {
      ASSERT_TRUE(std::isnan(value)) << bits;
      continue;
    }
    ASSERT_EQ(float_to_half(value), half) << bits;
  }
  EXPECT_EQ(half_to_float(0x3C00u), 1.0f);
  EXPECT_EQ(half_to_float(0xC000u), -2.0f);
  EXPECT_EQ(half_to_float(0x0001u), 0x1.0p-24f);  // smallest subnormal
  EXPECT_EQ(half_to_float(0x7BFFu), 65504.0f);    // largest finite
}

TEST(Half, FloatsRoundToTheNearestHalfTiesToEven) {
  EXPECT_EQ(float_to_half(1.0f + 0x1.0p-11f), 0x3C00u);      // tie -> even (down)
  EXPECT_EQ(float_to_half(1.0f + 3 * 0x1.0p-11f), 0x3C02u);  // tie -> even (up)
  EXPECT_EQ(float_to_half(1.0f + 0x1.0p-11f + 0x1.0p-20f), 0x3C01u);
  EXPECT_EQ(float_to_half(65520.0f), 0x7C00u);                 // rounds to infinity
  EXPECT_EQ(float_to_half(0x1.0p-25f + 0x1.0p-30f), 0x0001u);  // subnormal rounding up
  EXPECT_EQ(float_to_half(-0.0f), 0x8000u);
}

}  // namespace
}  // namespace t2mx::rig
