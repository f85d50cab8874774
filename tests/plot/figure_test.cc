// Figures: data lands where the layout says (linear, log and equal-aspect axes), ticks, titles
// and the legend are drawn beside it, the PNG decodes to the rendered pixels, bad input names
// the panel and series, and a file is written atomically.
#include <gtest/gtest.h>

#include <cairo.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>

#include "tests/support/scratch_files.h"
#include "tools/plot/figure.h"

namespace t2mx::plot {
namespace {

constexpr std::uint32_t kWhite = 0xffffff;

std::uint32_t rgb(const Color& c) {
  const auto byte = [](double v) { return static_cast<std::uint32_t>(std::lround(v * 255.0)); };
  return (byte(c.r) << 16) | (byte(c.g) << 8) | byte(c.b);
}

// Red, green and blue of a pixel within `tolerance` of a colour (antialiased edges blend).
bool near_colour(std::uint32_t pixel, std::uint32_t colour, int tolerance) {
  for (int shift : {16, 8, 0}) {
    const int a = static_cast<int>((pixel >> shift) & 0xff);
    const int b = static_cast<int>((colour >> shift) & 0xff);
    if (std::abs(a - b) > tolerance) return false;
  }
  return true;
}

// Pixels in the box [x0, x1] x [y0, y1] that are far from white (text, lines).
int dark_pixels(const RgbImage& image, int x0, int y0, int x1, int y1) {
  int count = 0;
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const std::uint32_t p = image.at(x, y);
      count += ((p >> 16) & 0xff) < 128 && ((p >> 8) & 0xff) < 128 && (p & 0xff) < 128;
    }
  }
  return count;
}

bool box_has_colour(const RgbImage& image, int x0, int y0, int x1, int y1, std::uint32_t colour) {
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      if (near_colour(image.at(x, y), colour, 24)) return true;
    }
  }
  return false;
}

Figure one_panel_figure() {
  Figure figure(480, 320);
  Panel& p = figure.add_panel(0, 0);
  p.title = "a title";
  p.x.label = "step";
  p.y.label = "loss";
  p.y.unit = "nats";
  p.x.min = 0.0;
  p.x.max = 4.0;
  p.y.min = 0.0;
  p.y.max = 6.0;
  PointSet point;
  point.name = "marker";
  point.x = {2.0};
  point.y = {3.0};
  point.color = palette_color(3);
  point.radius = 4.0;
  p.add(point);
  LineSeries line;
  line.name = "rising";
  line.x = {0.5, 3.5};
  line.y = {1.0, 5.0};
  line.color = palette_color(0);
  line.width = 3.0;
  p.add(line);
  return figure;
}

TEST(PlotFigure, DataLandsWhereTheLayoutSays) {
  const Figure figure = one_panel_figure();
  Result<RgbImage> image = figure.render();
  ASSERT_TRUE(image.ok()) << image.status().message();
  const PanelLayout layout = figure.layout(0);
  EXPECT_NEAR(layout.pixel_x(0.0), layout.left, 1e-9);
  EXPECT_NEAR(layout.pixel_y(0.0), layout.bottom, 1e-9);
  EXPECT_NEAR(layout.pixel_x(4.0), layout.right, 1e-9);
  const int px = static_cast<int>(std::lround(layout.pixel_x(2.0)));
  const int py = static_cast<int>(std::lround(layout.pixel_y(3.0)));
  EXPECT_TRUE(near_colour(image->at(px, py), rgb(palette_color(3)), 8));
  // The line passes through its midpoint (2, 3) too, and through (1.25, 2) on its way.
  const int lx = static_cast<int>(std::lround(layout.pixel_x(1.25)));
  const int ly = static_cast<int>(std::lround(layout.pixel_y(2.0)));
  EXPECT_TRUE(box_has_colour(*image, lx - 1, ly - 1, lx + 1, ly + 1, rgb(palette_color(0))));
  // Far from the data inside the plot area: white (or grid grey), never a series colour.
  const std::uint32_t empty =
      image->at(static_cast<int>(layout.pixel_x(3.5)), static_cast<int>(layout.pixel_y(1.1)));
  EXPECT_TRUE(near_colour(empty, kWhite, 40)) << std::hex << empty;
}

TEST(PlotFigure, TicksTitlesAndLegendAreDrawnBesideThePlot) {
  const Figure figure = one_panel_figure();
  Result<RgbImage> image = figure.render();
  ASSERT_TRUE(image.ok());
  const PanelLayout layout = figure.layout(0);
  const int left = static_cast<int>(layout.left), bottom = static_cast<int>(layout.bottom);
  // Tick labels left of the frame at a tick value (0..6 is ticked 0, 2, 4, 6 at this height).
  const int y4 = static_cast<int>(std::lround(layout.pixel_y(4.0)));
  EXPECT_GT(dark_pixels(*image, left - 40, y4 - 6, left - 6, y4 + 6), 10);
  // x tick labels below the frame, the x title below them, the rotated y title at the far left.
  EXPECT_GT(dark_pixels(*image, left, bottom + 6, static_cast<int>(layout.right), bottom + 22), 20);
  EXPECT_GT(dark_pixels(*image, left, bottom + 24, static_cast<int>(layout.right), bottom + 42),
            10);
  EXPECT_GT(dark_pixels(*image, 0, static_cast<int>(layout.top), left - 44, bottom), 10);
  // The panel title above the frame.
  EXPECT_GT(dark_pixels(*image, left, 0, static_cast<int>(layout.right),
                        static_cast<int>(layout.top) - 3),
            10);
  // The legend (top-left is empty of data for a rising line and a central point): a sample of
  // each series colour and dark text beside it.
  const int lx0 = left + 4, ly0 = static_cast<int>(layout.top) + 4;
  EXPECT_TRUE(box_has_colour(*image, lx0, ly0, lx0 + 40, ly0 + 40, rgb(palette_color(0))));
  EXPECT_TRUE(box_has_colour(*image, lx0, ly0, lx0 + 40, ly0 + 40, rgb(palette_color(3))));
  EXPECT_GT(dark_pixels(*image, lx0 + 30, ly0, lx0 + 110, ly0 + 40), 20);
}

TEST(PlotFigure, LogAxisPutsEveryDecadeAtEqualDistance) {
  Figure figure(400, 300);
  Panel& p = figure.add_panel(0, 0);
  p.y.scale = AxisScale::kLog10;
  LineSeries falling;
  for (int i = 0; i <= 20; ++i) {
    falling.x.push_back(i);
    falling.y.push_back(10.0 * std::pow(0.01, i / 20.0));  // 10 down to 0.1
  }
  falling.y[10] = -1.0;  // not plottable on a log axis: a gap, no error
  p.add(falling);
  ASSERT_TRUE(figure.render().ok());
  const PanelLayout layout = figure.layout(0);
  EXPECT_DOUBLE_EQ(layout.y_lo, 0.1);
  EXPECT_DOUBLE_EQ(layout.y_hi, 10.0);
  EXPECT_NEAR(layout.pixel_y(1.0), 0.5 * (layout.top + layout.bottom), 1e-9);
  EXPECT_NEAR(layout.pixel_y(0.1) - layout.pixel_y(1.0), layout.pixel_y(1.0) - layout.pixel_y(10.0),
              1e-9);
}

TEST(PlotFigure, EqualAspectGivesBothAxesTheSameScale) {
  Figure figure(600, 300);
  Panel& p = figure.add_panel(0, 0);
  p.equal_aspect = true;
  p.x.ticks = p.y.ticks = false;
  SegmentSet bone;
  bone.segments = {{0.0, 0.0, 0.0, 1.8}};  // a tall, thin thing
  p.add(bone);
  const PanelLayout l = figure.layout(0);
  EXPECT_NEAR((l.x_hi - l.x_lo) / (l.right - l.left), (l.y_hi - l.y_lo) / (l.bottom - l.top), 1e-9);
  EXPECT_LE(l.y_lo, 0.0);
  EXPECT_GE(l.y_hi, 1.8);
}

TEST(PlotFigure, PanelsSpanTheirCells) {
  Figure figure(600, 400, 2, 3);
  figure.title = "grid";
  figure.add_panel(0, 0);
  figure.add_panel(1, 0, 1, 3);
  const PanelLayout small = figure.layout(0), wide = figure.layout(1);
  EXPECT_LT(small.right, 200.0);
  EXPECT_GT(wide.right, 400.0);
  EXPECT_GT(wide.top, small.bottom);
  EXPECT_TRUE(figure.render().ok());
}

TEST(PlotFigure, PngDecodesToTheRenderedImage) {
  const Figure figure = one_panel_figure();
  Result<RgbImage> image = figure.render();
  Result<std::string> png = figure.to_png();
  ASSERT_TRUE(image.ok() && png.ok());
  ASSERT_GT(png->size(), 8u);
  EXPECT_EQ(png->compare(0, 8, "\x89PNG\r\n\x1a\n"), 0);
  struct Reader {
    const std::string* bytes;
    std::size_t at = 0;
  } reader{&png.value()};
  cairo_surface_t* decoded = cairo_image_surface_create_from_png_stream(
      [](void* closure, unsigned char* data, unsigned int length) {
        auto* r = static_cast<Reader*>(closure);
        if (r->at + length > r->bytes->size()) return CAIRO_STATUS_READ_ERROR;
        std::copy(r->bytes->begin() + r->at, r->bytes->begin() + r->at + length, data);
        r->at += length;
        return CAIRO_STATUS_SUCCESS;
      },
      &reader);
  ASSERT_EQ(cairo_surface_status(decoded), CAIRO_STATUS_SUCCESS);
  ASSERT_EQ(cairo_image_surface_get_width(decoded), image->width);
  ASSERT_EQ(cairo_image_surface_get_height(decoded), image->height);
  const unsigned char* data = cairo_image_surface_get_data(decoded);
  const int stride = cairo_image_surface_get_stride(decoded);
  int differing = 0;
  for (int y = 0; y < image->height; ++y) {
    const auto* row = reinterpret_cast<const std::uint32_t*>(data + y * stride);
    for (int x = 0; x < image->width; ++x) differing += (row[x] & 0xffffff) != image->at(x, y);
  }
  cairo_surface_destroy(decoded);
  EXPECT_EQ(differing, 0);
}

TEST(PlotFigure, BadInputIsRejectedNamingThePanelAndSeries) {
  Figure figure(300, 200);
  Panel& p = figure.add_panel(0, 0);
  p.title = "losses";
  LineSeries line;
  line.name = "train body";
  line.x = {1, 2, 3};
  line.y = {1, 2};
  p.add(line);
  Result<RgbImage> image = figure.render();
  ASSERT_EQ(image.status().code(), StatusCode::kInvalidArgument);
  EXPECT_NE(std::string(image.status().message()).find("train body"), std::string::npos);
  EXPECT_NE(std::string(image.status().message()).find("losses"), std::string::npos);

  Figure log_figure(300, 200);
  Panel& q = log_figure.add_panel(0, 0);
  q.y.label = "loss";
  q.y.scale = AxisScale::kLog10;
  q.y.min = 0.0;
  EXPECT_NE(std::string(log_figure.render().status().message()).find("log axis"),
            std::string::npos);

  Figure cells(300, 200, 1, 2);
  cells.add_panel(0, 1, 1, 2);
  EXPECT_EQ(cells.render().status().code(), StatusCode::kInvalidArgument);
  EXPECT_EQ(Figure(4, 4).render().status().code(), StatusCode::kInvalidArgument);
}

TEST(PlotFigure, WritePngReplacesTheFileAndNamesAnUnwritablePath) {
  const std::string path = test_support::scratch_path("figure.png");
  std::ofstream(path) << "old contents";
  const Figure figure = one_panel_figure();
  ASSERT_TRUE(figure.write_png(path).is_ok());
  std::ifstream in(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(bytes, figure.to_png().value());
  const std::string missing = test_support::scratch_path("no_such_folder") + "/x/figure.png";
  const Status status = figure.write_png(missing);
  EXPECT_EQ(status.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(status.message()).find(missing), std::string::npos);
}

}  // namespace
}  // namespace t2mx::plot
