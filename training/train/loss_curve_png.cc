// Loss-curve rendering and the minimal PNG encoder (see loss_curve_png.h).
#include "training/train/loss_curve_png.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

namespace t2mx::train {
namespace {

constexpr Rgb kGrid{225, 225, 225};
constexpr Rgb kPalette[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                            {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                            {188, 189, 34},  {23, 190, 207}};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

// Bresenham line.
void draw_line(RgbImage* image, int x0, int y0, int x1, int y1, Rgb colour) {
  const int dx = std::abs(x1 - x0);
  const int dy = -std::abs(y1 - y0);
  const int sx = x0 < x1 ? 1 : -1;
  const int sy = y0 < y1 ? 1 : -1;
  int error = dx + dy;
  while (true) {
    image->set(x0, y0, colour);
    if (x0 == x1 && y0 == y1) break;
    const int twice = 2 * error;
    if (twice >= dy) {
      error += dy;
      x0 += sx;
    }
    if (twice <= dx) {
      error += dx;
      y0 += sy;
    }
  }
}

void fill_rect(RgbImage* image, int x0, int y0, int x1, int y1, Rgb colour) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) image->set(x, y, colour);
  }
}

bool plottable(double value) {
  return std::isfinite(value) && value > 0.0;
}

void append_be32(std::string* out, std::uint32_t value) {
  const char bytes[4] = {static_cast<char>(value >> 24), static_cast<char>(value >> 16),
                         static_cast<char>(value >> 8), static_cast<char>(value)};
  out->append(bytes, 4);
}

void append_chunk(std::string* out, const char type[4], const std::string& data) {
  append_be32(out, static_cast<std::uint32_t>(data.size()));
  std::string body(type, 4);
  body += data;
  out->append(body);
  const uLong crc = crc32(crc32(0L, Z_NULL, 0), reinterpret_cast<const Bytef*>(body.data()),
                          static_cast<uInt>(body.size()));
  append_be32(out, static_cast<std::uint32_t>(crc));
}

}  // namespace

Rgb RgbImage::at(int x, int y) const {
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  return Rgb{pixels[i], pixels[i + 1], pixels[i + 2]};
}

void RgbImage::set(int x, int y, Rgb colour) {
  if (x < 0 || y < 0 || x >= width || y >= height) return;
  const std::size_t i = (static_cast<std::size_t>(y) * width + x) * 3;
  pixels[i] = colour.r;
  pixels[i + 1] = colour.g;
  pixels[i + 2] = colour.b;
}

Rgb loss_curve_colour(int index) {
  return kPalette[index % kPaletteSize];
}

PlotArea loss_curve_plot_area(int width, int height) {
  // Room on the right for the legend swatches.
  return PlotArea{40, 20, std::max(41, width - 60), std::max(21, height - 30)};
}

RgbImage render_loss_curves(const std::vector<LossSeries>& series, int width, int height) {
  RgbImage image;
  image.width = width;
  image.height = height;
  image.pixels.assign(static_cast<std::size_t>(width) * height * 3, 255);
  const PlotArea area = loss_curve_plot_area(width, height);

  double min_step = INFINITY, max_step = -INFINITY, min_value = INFINITY, max_value = -INFINITY;
  for (const LossSeries& s : series) {
    for (std::size_t i = 0; i < s.steps.size() && i < s.values.size(); ++i) {
      if (!plottable(s.values[i])) continue;
      min_step = std::min(min_step, s.steps[i]);
      max_step = std::max(max_step, s.steps[i]);
      min_value = std::min(min_value, s.values[i]);
      max_value = std::max(max_value, s.values[i]);
    }
  }
  const bool any_point = std::isfinite(min_step);
  // y range: whole decades around the data, so grid lines fall on the frame.
  const double low_decade = any_point ? std::floor(std::log10(min_value)) : 0.0;
  double high_decade = any_point ? std::ceil(std::log10(max_value)) : 1.0;
  if (high_decade <= low_decade) high_decade = low_decade + 1.0;
  if (!any_point || max_step <= min_step) max_step = (any_point ? min_step : 0.0) + 1.0;
  if (!any_point) min_step = 0.0;

  const auto to_x = [&](double step) {
    return area.left + static_cast<int>(std::lround((step - min_step) / (max_step - min_step) *
                                                    (area.right - area.left)));
  };
  const auto to_y = [&](double value) {
    const double t = (std::log10(value) - low_decade) / (high_decade - low_decade);
    return area.bottom - static_cast<int>(std::lround(t * (area.bottom - area.top)));
  };

  // Grid: a line per decade, ticks at 2..9 times each decade on the left axis.
  for (double decade = low_decade; decade <= high_decade; decade += 1.0) {
    const int y = to_y(std::pow(10.0, decade));
    draw_line(&image, area.left, y, area.right, y, kGrid);
    draw_line(&image, area.left - 6, y, area.left, y, kPlotAxis);
    if (decade < high_decade) {
      for (int m = 2; m <= 9; ++m) {
        const int ym = to_y(m * std::pow(10.0, decade));
        draw_line(&image, area.left - 3, ym, area.left, ym, kPlotAxis);
      }
    }
  }
  // x ticks at tenths of the step range.
  for (int i = 0; i <= 10; ++i) {
    const int x = area.left + (area.right - area.left) * i / 10;
    draw_line(&image, x, area.bottom, x, area.bottom + 4, kPlotAxis);
  }

  for (std::size_t s = 0; s < series.size(); ++s) {
    const Rgb colour = loss_curve_colour(static_cast<int>(s));
    bool have_previous = false;
    int px = 0, py = 0;
    for (std::size_t i = 0; i < series[s].steps.size() && i < series[s].values.size(); ++i) {
      if (!plottable(series[s].values[i])) {
        have_previous = false;
        continue;
      }
      const int x = to_x(series[s].steps[i]);
      const int y = to_y(series[s].values[i]);
      if (have_previous) {
        draw_line(&image, px, py, x, y, colour);
      } else {
        image.set(x, y, colour);
      }
      px = x;
      py = y;
      have_previous = true;
    }
    // Legend: a 12x8 swatch per series, top to bottom, right of the frame.
    const int top = area.top + static_cast<int>(s) * 14;
    fill_rect(&image, area.right + 12, top, area.right + 23, top + 7, colour);
  }

  // Frame last, so curves on the boundary do not hide it.
  draw_line(&image, area.left, area.top, area.right, area.top, kPlotAxis);
  draw_line(&image, area.left, area.bottom, area.right, area.bottom, kPlotAxis);
  draw_line(&image, area.left, area.top, area.left, area.bottom, kPlotAxis);
  draw_line(&image, area.right, area.top, area.right, area.bottom, kPlotAxis);
  return image;
}

Status write_png(const std::string& path, const RgbImage& image) {
  if (image.width <= 0 || image.height <= 0 ||
      image.pixels.size() != static_cast<std::size_t>(image.width) * image.height * 3) {
    return Status::error(StatusCode::kInvalidArgument, "image %dx%d with %zu bytes", image.width,
                         image.height, image.pixels.size());
  }
  // Scanlines, each prefixed by filter type 0 (None).
  const std::size_t row_bytes = static_cast<std::size_t>(image.width) * 3;
  std::string raw;
  raw.reserve((row_bytes + 1) * image.height);
  for (int y = 0; y < image.height; ++y) {
    raw.push_back('\0');
    raw.append(reinterpret_cast<const char*>(image.pixels.data()) + y * row_bytes, row_bytes);
  }
  uLongf compressed_size = compressBound(static_cast<uLong>(raw.size()));
  std::string compressed(compressed_size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(&compressed[0]), &compressed_size,
                reinterpret_cast<const Bytef*>(raw.data()), static_cast<uLong>(raw.size()),
                Z_BEST_COMPRESSION) != Z_OK) {
    return Status::error(StatusCode::kInternal, "zlib could not compress %s", path.c_str());
  }
  compressed.resize(compressed_size);

  std::string png("\x89PNG\r\n\x1a\n", 8);
  std::string header;
  append_be32(&header, static_cast<std::uint32_t>(image.width));
  append_be32(&header, static_cast<std::uint32_t>(image.height));
  header += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, filter 0, no interlace
  append_chunk(&png, "IHDR", header);
  append_chunk(&png, "IDAT", compressed);
  append_chunk(&png, "IEND", std::string());

  const std::string temp = path + ".tmp";
  std::FILE* file = std::fopen(temp.c_str(), "wb");
  if (file == nullptr) return Status::error(StatusCode::kIoError, "cannot create %s", temp.c_str());
  const bool written = std::fwrite(png.data(), 1, png.size(), file) == png.size();
  if (std::fclose(file) != 0 || !written) {
    std::remove(temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot write %s", temp.c_str());
  }
  if (std::rename(temp.c_str(), path.c_str()) != 0) {
    std::remove(temp.c_str());
    return Status::error(StatusCode::kIoError, "cannot rename %s onto %s", temp.c_str(),
                         path.c_str());
  }
  return Status::success();
}

Status write_loss_curve_png(const std::string& path, const std::vector<LossSeries>& series,
                            int width, int height) {
  return write_png(path, render_loss_curves(series, width, height));
}

}  // namespace t2mx::train
