// The loss-curve image of a training run, drawn with the plotting library (tools/plot): one panel
// per unit (a VQ expert's losses in normalised feature units beside its codebook perplexity in
// codes; the GPT's cross-entropies in nats), optimizer step on x, the loss with its unit on y
// (log-10 when the panel's values span 20x or more; a term that is 0 throughout, like an
// expert's unused velocity term, is left out of that choice and, on a log axis, listed in the
// legend as "(0 throughout)" instead of drawn), a legend naming every series. A train
// series is drawn twice: every step as a light line and its running mean as the solid line the
// legend names; validation is dashed with a dot at every measurement. Torch-free.
#pragma once

#include <string>
#include <vector>

#include "runtime/core/status.h"
#include "tools/plot/figure.h"

namespace t2mx::train {

struct LossSeries {
  std::string name;  // legend entry, e.g. "train loss", "val loss"
  std::string unit;  // series with the same unit share a panel ("nats", "codes", ...)
  std::vector<double> steps;
  std::vector<double> values;  // same length as steps; values that are not finite are skipped
  bool validation = false;     // dashed with markers, no running mean
};

// Whether a panel with these values uses a log-10 y axis: all finite values > 0, spanning at
// least 20x (about 1.3 decades).
bool wants_log_scale(const std::vector<double>& values);

// The running mean the solid train line shows: window = max(1, round(n / 60)) steps, centred,
// truncated at the ends.
std::vector<double> running_mean(const std::vector<double>& values);

// The figure: `title` across the top, one panel per unit (in the order units first appear).
plot::Figure loss_curve_figure(const std::string& title, const std::vector<LossSeries>& series,
                               int width = 1000, int panel_height = 420);

// loss_curve_figure written as PNG at `path` (atomically). Errors: the plot library's (kIoError
// naming the path).
Status write_loss_curve_png(const std::string& path, const std::string& title,
                            const std::vector<LossSeries>& series);

}  // namespace t2mx::train
