// The loss-curve image of a training run: an RGB PNG with a plot frame, one line per loss
// series on a log-10 y axis (grid lines at every decade, minor ticks at 2..9), step on the x
// axis, and a legend of colour swatches in series order (the same order as the CSV log's
// columns; colours from loss_curve_colour). A minimal PNG encoder (zlib for the IDAT stream and
// the CRC) lives here too. Torch-free.
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "runtime/core/status.h"

namespace t2mx::train {

struct LossSeries {
  std::string name;
  std::vector<double> steps;
  std::vector<double> values;  // same length as steps; values <= 0 or not finite are skipped
};

struct Rgb {
  std::uint8_t r, g, b;
  bool operator==(const Rgb& o) const { return r == o.r && g == o.g && b == o.b; }
};

// An owned RGB image, row-major, top row first.
struct RgbImage {
  int width = 0;
  int height = 0;
  std::vector<std::uint8_t> pixels;  // width * height * 3
  Rgb at(int x, int y) const;
  void set(int x, int y, Rgb colour);  // ignores points outside
};

// Colour of series `index` (a fixed palette, cycled).
Rgb loss_curve_colour(int index);
inline constexpr Rgb kPlotBackground{255, 255, 255};
inline constexpr Rgb kPlotAxis{0, 0, 0};

// Where the plot area lies inside the image (pixels), for tests and readers of the image.
struct PlotArea {
  int left, top, right, bottom;  // inclusive bounds of the frame
};
PlotArea loss_curve_plot_area(int width, int height);

// Draws the curves. Series with no plottable point are listed in the legend but draw nothing.
RgbImage render_loss_curves(const std::vector<LossSeries>& series, int width, int height);

// Encodes an RGB image as PNG (8-bit truecolour, filter 0, one IDAT) and writes it to `path`
// (via "<path>.tmp" and rename). Errors: kInvalidArgument for an empty image, kIoError naming
// the file.
Status write_png(const std::string& path, const RgbImage& image);

// Both steps: render and write.
Status write_loss_curve_png(const std::string& path, const std::vector<LossSeries>& series,
                            int width = 800, int height = 500);

}  // namespace t2mx::train
