// Loss-curve images: one panel per unit with titled axes, a log-10 y axis only where losses span
// decades, a legend entry per series, the running mean the solid line shows, the curve where its
// values say, and an unwritable path named.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "tests/support/scratch_files.h"
#include "training/train/loss_curve_plot.h"

namespace t2mx::train {
namespace {

// A VQ-like run: four falling losses in one unit, a perplexity in codes, a validation loss.
std::vector<LossSeries> vq_like_series() {
  std::vector<LossSeries> series;
  const char* names[4] = {"train loss", "train reconstruction", "train commitment",
                          "train velocity"};
  for (int k = 0; k < 4; ++k) {
    LossSeries s{names[k], "normalised feature units", {}, {}, false};
    for (int step = 1; step <= 300; ++step) {
      s.steps.push_back(step);
      s.values.push_back((k + 1) * 0.5 * std::pow(0.99, step));  // about 2 decades each
    }
    series.push_back(s);
  }
  LossSeries perplexity{"train perplexity", "codes", {}, {}, false};
  LossSeries val{"val loss", "normalised feature units", {}, {}, true};
  for (int step = 1; step <= 300; ++step) {
    perplexity.steps.push_back(step);
    perplexity.values.push_back(40.0 + step * 0.3);
    if (step % 30 == 0) {
      val.steps.push_back(step);
      val.values.push_back(0.6 * std::pow(0.99, step));
    }
  }
  series.push_back(perplexity);
  series.push_back(val);
  return series;
}

TEST(LossCurvePlot, LogScaleOnlyForPositiveValuesSpanningDecades) {
  EXPECT_TRUE(wants_log_scale({5.0, 1.0, 0.2}));
  EXPECT_FALSE(wants_log_scale({5.6, 3.1, 1.97}));  // under 20x: linear reads better
  EXPECT_FALSE(wants_log_scale({5.0, 0.0, 0.01}));  // a zero cannot be on a log axis
  EXPECT_FALSE(wants_log_scale({}));
  EXPECT_TRUE(wants_log_scale({100.0, NAN, 1.0}));  // non-finite values are skipped
}

TEST(LossCurvePlot, RunningMeanKeepsLengthAndSmoothsNoise) {
  std::vector<double> noisy;
  for (int i = 0; i < 600; ++i) noisy.push_back(1.0 + (i % 2 == 0 ? 0.5 : -0.5));
  const std::vector<double> mean = running_mean(noisy);
  ASSERT_EQ(mean.size(), noisy.size());  // window 10
  for (int i = 20; i < 580; ++i) EXPECT_NEAR(mean[i], 1.0, 1e-12) << i;
  EXPECT_EQ(running_mean({3.0}), std::vector<double>{3.0});
}

TEST(LossCurvePlot, OnePanelPerUnitWithTitledAxesAndNamedSeries) {
  const plot::Figure figure = loss_curve_figure("vq_body losses", vq_like_series());
  ASSERT_EQ(figure.num_panels(), 2u);
  const plot::Panel& losses = figure.panel(0);
  EXPECT_EQ(losses.y.title(), "loss (normalised feature units)");
  EXPECT_EQ(losses.x.title(), "optimizer step");
  EXPECT_EQ(losses.y.scale, plot::AxisScale::kLog10);
  const plot::Panel& perplexity = figure.panel(1);
  EXPECT_EQ(perplexity.y.title(), "perplexity (codes)");
  EXPECT_EQ(perplexity.y.scale, plot::AxisScale::kLinear);
  // Legend names: every train series once (its mean line), and the validation series.
  std::vector<std::string> named;
  for (const plot::LineSeries& line : losses.lines()) {
    if (!line.name.empty()) named.push_back(line.name);
  }
  EXPECT_EQ(named, (std::vector<std::string>{"train loss", "train reconstruction",
                                             "train commitment", "train velocity", "val loss"}));
  EXPECT_EQ(losses.lines().back().style, plot::LineStyle::kDashed);
  EXPECT_TRUE(losses.lines().back().markers);
}

// A hand expert's velocity term is 0 throughout (alpha = 0): the other terms still get the log
// axis their decades need, and the zero term is named as such instead of drawn.
TEST(LossCurvePlot, TermThatIsZeroThroughoutDoesNotForceALinearAxis) {
  std::vector<LossSeries> series = vq_like_series();
  for (double& v : series[3].values) v = 0.0;  // "train velocity"
  const plot::Figure figure = loss_curve_figure("vq_hand", series);
  const plot::Panel& losses = figure.panel(0);
  EXPECT_EQ(losses.y.scale, plot::AxisScale::kLog10);
  bool listed = false;
  for (const plot::LineSeries& line : losses.lines()) {
    if (line.name == "train velocity (0 throughout)") listed = line.x.empty();
    EXPECT_NE(line.name, "train velocity");
  }
  EXPECT_TRUE(listed);
  EXPECT_TRUE(figure.render().ok());
}

TEST(LossCurvePlot, TheSolidCurveIsDrawnWhereItsValuesSay) {
  const plot::Figure figure = loss_curve_figure("run", vq_like_series());
  Result<plot::RgbImage> image = figure.render();
  ASSERT_TRUE(image.ok()) << image.status().message();
  const plot::PanelLayout layout = figure.layout(0);
  // "train loss" (the first colour) at step 150: 0.5 * 0.99^150.
  const double value = 0.5 * std::pow(0.99, 150);
  const int x = static_cast<int>(std::lround(layout.pixel_x(150.0)));
  const int y = static_cast<int>(std::lround(layout.pixel_y(value)));
  const plot::Color c = plot::palette_color(0);
  bool found = false;
  for (int dy = -2; dy <= 2 && !found; ++dy) {
    const std::uint32_t p = image->at(x, y + dy);
    found = std::abs(static_cast<int>(p >> 16) - static_cast<int>(c.r * 255)) < 30 &&
            std::abs(static_cast<int>((p >> 8) & 0xff) - static_cast<int>(c.g * 255)) < 30 &&
            std::abs(static_cast<int>(p & 0xff) - static_cast<int>(c.b * 255)) < 30;
  }
  EXPECT_TRUE(found);
  EXPECT_DOUBLE_EQ(layout.x_lo, 0.0);
  EXPECT_DOUBLE_EQ(layout.x_hi, 300.0);
}

TEST(LossCurvePlot, WritesAPngAndNamesAnUnwritablePath) {
  const std::string path = test_support::scratch_path("vq_loss.png");
  ASSERT_TRUE(write_loss_curve_png(path, "vq", vq_like_series()).is_ok());
  // Empty logs (a run that has not logged yet) still give a framed image.
  ASSERT_TRUE(write_loss_curve_png(test_support::scratch_path("empty.png"), "empty",
                                   {LossSeries{"train loss", "nats", {}, {}, false}})
                  .is_ok());
  const Status status = write_loss_curve_png("/nonexistent-folder/x.png", "x", vq_like_series());
  EXPECT_EQ(status.code(), StatusCode::kIoError);
  EXPECT_NE(std::string(status.message()).find("/nonexistent-folder/x.png"), std::string::npos);
}

}  // namespace
}  // namespace t2mx::train
