// RowDropout: torch's dropout draw for draw on a whole batch, and on a slice of rows the mask
// those rows get in the whole batch (what data-parallel ranks need), also through the GPT.
#include <gtest/gtest.h>

#include <torch/torch.h>

#include "tests/models/tiny_gpt_config.h"
#include "training/models/gpt.h"
#include "training/models/row_dropout.h"

namespace t2mx::models {
namespace {

TEST(RowDropout, OnTheWholeBatchItIsTorchDropoutDrawForDraw) {
  const torch::Tensor x = torch::randn({4, 5, 6});
  RowDropout dropout(0.3);
  dropout->train();
  torch::manual_seed(7);
  const torch::Tensor ours = dropout(x);
  torch::manual_seed(7);
  const torch::Tensor theirs = torch::dropout(x, 0.3, /*train=*/true);
  EXPECT_TRUE(torch::equal(ours, theirs));
  EXPECT_GT((ours == 0).sum().item<int64_t>(), 0);  // it did drop
}

TEST(RowDropout, EachSliceOfRowsGetsItsMaskInTheWholeBatch) {
  const torch::Tensor x = torch::randn({6, 3, 5});
  RowDropout dropout(0.5);
  dropout->train();
  torch::manual_seed(11);
  const torch::Tensor whole = dropout(x);
  for (const BatchRows rows : {BatchRows{0, 2, 6}, BatchRows{2, 2, 6}, BatchRows{4, 2, 6}}) {
    dropout->set_rows(&rows);
    torch::manual_seed(11);
    const torch::Tensor part = dropout(x.slice(0, rows.first, rows.first + rows.count));
    EXPECT_TRUE(torch::equal(part, whole.slice(0, rows.first, rows.first + rows.count)))
        << "rows from " << rows.first;
  }
}

TEST(RowDropout, EvalModeAndZeroRateLeaveTheInput) {
  const torch::Tensor x = torch::randn({2, 3});
  RowDropout dropout(0.5);
  dropout->eval();
  EXPECT_TRUE(torch::equal(dropout(x), x));
  RowDropout none(0.0);
  none->train();
  EXPECT_TRUE(torch::equal(none(x), x));
}

TEST(RowDropout, AGptOnHalfTheBatchComputesThoseRowsOfTheWholeBatch) {
  GptConfig config = tiny_gpt();
  config.dropout = 0.2f;
  torch::manual_seed(0);
  MultiIndexGpt gpt(config);
  gpt->train();
  const torch::Tensor text = torch::randn({4, 5});
  const torch::Tensor tokens = torch::randint(8, {4, 6}, torch::kLong);
  torch::manual_seed(5);
  const GptLogits whole = gpt(text, tokens);
  const BatchRows second_half{2, 2, 4};
  gpt->set_batch_rows(&second_half);
  torch::manual_seed(5);
  const GptLogits half = gpt(text.slice(0, 2, 4), tokens.slice(0, 2, 4));
  EXPECT_TRUE(torch::allclose(half.body, whole.body.slice(0, 2, 4), 1e-5, 1e-6));
  EXPECT_TRUE(torch::allclose(half.face, whole.face.slice(0, 2, 4), 1e-5, 1e-6));
  // Without the rows the half batch draws masks of its own shape: other values.
  gpt->set_batch_rows(nullptr);
  torch::manual_seed(5);
  const GptLogits unsliced = gpt(text.slice(0, 2, 4), tokens.slice(0, 2, 4));
  EXPECT_FALSE(torch::allclose(unsliced.body, whole.body.slice(0, 2, 4), 1e-5, 1e-6));
}

}  // namespace
}  // namespace t2mx::models
