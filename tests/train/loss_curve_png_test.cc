// Tests of the loss-curve image and its PNG encoder: the file is decoded back here with zlib
// (chunk CRCs, IHDR, inflated scanlines) and pixels are checked against the plot geometry.
#include "training/train/loss_curve_png.h"
#include "tests/support/scratch_files.h"

#include <gtest/gtest.h>
#include <unistd.h>
#include <zlib.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <string>

namespace t2mx::train {
namespace {

std::uint32_t be32(const std::string& bytes, std::size_t at) {
  return (std::uint32_t(std::uint8_t(bytes[at])) << 24) |
         (std::uint32_t(std::uint8_t(bytes[at + 1])) << 16) |
         (std::uint32_t(std::uint8_t(bytes[at + 2])) << 8) |
         std::uint32_t(std::uint8_t(bytes[at + 3]));
}

// A decoder for what write_png produces (8-bit RGB, filter 0 rows, no interlace); it checks
// every chunk's CRC and fails the test on anything else.
RgbImage decode_png(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  RgbImage image;
  EXPECT_GE(bytes.size(), 8u);
  EXPECT_EQ(bytes.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
  std::string idat;
  bool saw_end = false;
  for (std::size_t at = 8; at + 12 <= bytes.size();) {
    const std::uint32_t length = be32(bytes, at);
    const std::string type = bytes.substr(at + 4, 4);
    const std::string data = bytes.substr(at + 8, length);
    const uLong crc = crc32(crc32(0L, Z_NULL, 0),
                            reinterpret_cast<const Bytef*>(bytes.data() + at + 4), length + 4);
    EXPECT_EQ(be32(bytes, at + 8 + length), static_cast<std::uint32_t>(crc)) << type;
    if (type == "IHDR") {
      image.width = static_cast<int>(be32(data, 0));
      image.height = static_cast<int>(be32(data, 4));
      EXPECT_EQ(data.substr(8), std::string("\x08\x02\x00\x00\x00", 5));
    } else if (type == "IDAT") {
      idat += data;
    } else if (type == "IEND") {
      saw_end = true;
    }
    at += 12 + length;
  }
  EXPECT_TRUE(saw_end);
  const std::size_t row = static_cast<std::size_t>(image.width) * 3 + 1;
  std::string raw(row * image.height, '\0');
  uLongf raw_size = raw.size();
  EXPECT_EQ(uncompress(reinterpret_cast<Bytef*>(&raw[0]), &raw_size,
                       reinterpret_cast<const Bytef*>(idat.data()), idat.size()),
            Z_OK);
  EXPECT_EQ(raw_size, raw.size());
  image.pixels.resize(static_cast<std::size_t>(image.width) * image.height * 3);
  for (int y = 0; y < image.height; ++y) {
    EXPECT_EQ(raw[y * row], '\0') << "filter byte of row " << y;
    std::copy(raw.begin() + y * row + 1, raw.begin() + (y + 1) * row,
              image.pixels.begin() + static_cast<std::size_t>(y) * image.width * 3);
  }
  return image;
}

bool column_has_colour(const RgbImage& image, int x, int y0, int y1, Rgb colour, int* found_y) {
  for (int y = y0; y <= y1; ++y) {
    if (image.at(x, y) == colour) {
      *found_y = y;
      return true;
    }
  }
  return false;
}

TEST(LossCurvePng, WrittenFileDecodesToTheRenderedImage) {
  LossSeries falling{"loss", {}, {}};
  LossSeries flat{"velocity", {}, {}};
  for (int step = 1; step <= 100; ++step) {
    falling.steps.push_back(step);
    falling.values.push_back(10.0 * std::pow(0.96, step));  // 9.6 down to 0.17
    flat.steps.push_back(step);
    flat.values.push_back(step == 50 ? 0.0 : 1.0);  // a zero (not plottable on log-y) is skipped
  }
  const std::string path = test_support::scratch_path("curve.png");
  ASSERT_TRUE(write_loss_curve_png(path, {falling, flat}, 320, 200).is_ok());
  const RgbImage decoded = decode_png(path);
  ASSERT_EQ(decoded.width, 320);
  ASSERT_EQ(decoded.height, 200);
  const RgbImage rendered = render_loss_curves({falling, flat}, 320, 200);
  EXPECT_EQ(decoded.pixels, rendered.pixels);

  const PlotArea area = loss_curve_plot_area(320, 200);
  EXPECT_EQ(decoded.at(0, 0), kPlotBackground);
  EXPECT_EQ(decoded.at(area.left, area.top), kPlotAxis);
  EXPECT_EQ(decoded.at(area.right, area.bottom), kPlotAxis);
  EXPECT_EQ(decoded.at((area.left + area.right) / 2, area.bottom), kPlotAxis);

  // The falling curve is high on the left and low on the right.
  const Rgb first = loss_curve_colour(0);
  int y_left = -1, y_right = -1;
  ASSERT_TRUE(column_has_colour(decoded, area.left + 2, area.top, area.bottom, first, &y_left));
  ASSERT_TRUE(column_has_colour(decoded, area.right - 2, area.top, area.bottom, first, &y_right));
  EXPECT_LT(y_left, y_right);
  // log-y over decades [0.1, 10]: 1.0 lies half way, where the flat series is drawn.
  const Rgb second = loss_curve_colour(1);
  int y_flat = -1;
  ASSERT_TRUE(column_has_colour(decoded, area.left + 40, area.top, area.bottom, second, &y_flat));
  EXPECT_NEAR(y_flat, (area.top + area.bottom) / 2.0, 1.0);
  // Legend swatches right of the frame, in series order.
  EXPECT_EQ(decoded.at(area.right + 15, area.top + 3), first);
  EXPECT_EQ(decoded.at(area.right + 15, area.top + 17), second);
  std::remove(path.c_str());
}

TEST(LossCurvePng, EmptySeriesStillGivesAFramedImage) {
  const std::string path = test_support::scratch_path("empty.png");
  ASSERT_TRUE(write_loss_curve_png(path, {LossSeries{"loss", {}, {}}}, 120, 90).is_ok());
  const RgbImage decoded = decode_png(path);
  EXPECT_EQ(decoded.width, 120);
  EXPECT_EQ(decoded.height, 90);
  const PlotArea area = loss_curve_plot_area(120, 90);
  EXPECT_EQ(decoded.at(area.left, area.bottom), kPlotAxis);
  std::remove(path.c_str());
}

TEST(LossCurvePng, UnwritablePathIsAnIoErrorNamingIt) {
  const Status status = write_loss_curve_png("/nonexistent-folder/x.png", {}, 50, 50);
  EXPECT_EQ(status.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(status.message()).find("/nonexistent-folder/x.png"), std::string::npos);
  EXPECT_EQ(write_png(test_support::scratch_path("never.png"), RgbImage{}).code(),
            StatusCode::kInvalidArgument);
}

}  // namespace
}  // namespace t2mx::train
