// Guo et al.'s metrics against closed forms and hand-computed cases.
#include "training/eval/metrics.h"

#include <cmath>
#include <random>
#include <set>
#include <string>

#include <gtest/gtest.h>

namespace t2mx::eval {
namespace {

Eigen::MatrixXd random_spd(int n, std::mt19937_64* random) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd a(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a(i, j) = normal(*random);
  return a * a.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
}

EmbeddingMatrix random_rows(int rows, int dim, std::mt19937_64* random) {
  std::normal_distribution<double> normal;
  EmbeddingMatrix x(rows, dim);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < dim; ++j) x(i, j) = normal(*random);
  return x;
}

TEST(Metrics, SymmetricSqrtSquaresBackToTheMatrix) {
  std::mt19937_64 random(1);
  const Eigen::MatrixXd a = random_spd(6, &random);
  const Eigen::MatrixXd root = symmetric_psd_sqrt(a);
  EXPECT_LT((root * root - a).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((root - root.transpose()).cwiseAbs().maxCoeff(), 1e-12);
  // PSD: its eigenvalues are the square roots of a's.
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> s(root);
  EXPECT_GT(s.eigenvalues().minCoeff(), 0.0);
}

TEST(Metrics, SymmetricSqrtOfDiagonalIsElementwiseAndClampsRoundingNegatives) {
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(3, 3);
  d(0, 0) = 4.0;
  d(1, 1) = 9.0;
  d(2, 2) = -1e-15;  // a rounding artefact of a PSD matrix
  const Eigen::MatrixXd root = symmetric_psd_sqrt(d);
  EXPECT_NEAR(root(0, 0), 2.0, 1e-12);
  EXPECT_NEAR(root(1, 1), 3.0, 1e-12);
  EXPECT_NEAR(root(2, 2), 0.0, 1e-12);
}

TEST(Metrics, CovarianceIsUnbiasedLikeNumpy) {
  EmbeddingMatrix x(3, 2);
  x << 1, 2, 3, 6, 5, 10;  // np.cov(x, rowvar=False) = [[4, 8], [8, 16]]
  const Eigen::MatrixXd c = row_covariance(x);
  EXPECT_NEAR(c(0, 0), 4.0, 1e-12);
  EXPECT_NEAR(c(0, 1), 8.0, 1e-12);
  EXPECT_NEAR(c(1, 1), 16.0, 1e-12);
  EXPECT_NEAR(row_mean(x)(1), 6.0, 1e-12);
}

TEST(Metrics, FidOfIdenticalSetsIsZero) {
  std::mt19937_64 random(2);
  const EmbeddingMatrix x = random_rows(50, 5, &random);
  EXPECT_NEAR(fid(x, x), 0.0, 1e-9);
}

TEST(Metrics, FidOfShiftedSetIsTheSquaredShift) {
  std::mt19937_64 random(3);
  const EmbeddingMatrix x = random_rows(40, 4, &random);
  Eigen::RowVectorXd shift(4);
  shift << 1.0, -2.0, 0.5, 3.0;
  const EmbeddingMatrix y = x.rowwise() + shift;
  EXPECT_NEAR(fid(x, y), shift.squaredNorm(), 1e-9);
}

TEST(Metrics, FrechetDistanceOfCommutingGaussiansMatchesClosedForm) {
  // S1 = R diag(a) R^T, S2 = R diag(b) R^T: FD = |mu1 - mu2|^2 + sum (sqrt a - sqrt b)^2.
  std::mt19937_64 random(4);
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(random_rows(4, 4, &random));
  const Eigen::MatrixXd r = qr.householderQ();
  Eigen::VectorXd a(4), b(4);
  a << 1.0, 4.0, 0.25, 9.0;
  b << 4.0, 1.0, 1.0, 16.0;
  Eigen::RowVectorXd mu1(4), mu2(4);
  mu1 << 0, 1, 2, 3;
  mu2 << 1, 1, 0, 3;
  const double expected = (mu1 - mu2).squaredNorm() + (a.cwiseSqrt() - b.cwiseSqrt()).squaredNorm();
  EXPECT_NEAR(frechet_distance(mu1, r * a.asDiagonal() * r.transpose(), mu2,
                               r * b.asDiagonal() * r.transpose()),
              expected, 1e-9);
}

TEST(Metrics, FrechetDistanceOfNonCommutingGaussiansMatchesTwoByTwoClosedForm) {
  // For 2x2 SPD A, B: tr((AB)^(1/2)) = sqrt(tr(AB) + 2 sqrt(det(AB))).
  Eigen::MatrixXd a(2, 2), b(2, 2);
  a << 2.0, 0.5, 0.5, 1.0;
  b << 1.0, -0.3, -0.3, 3.0;
  const Eigen::MatrixXd ab = a * b;
  const double cross = std::sqrt(ab.trace() + 2.0 * std::sqrt(ab.determinant()));
  const Eigen::RowVectorXd mu = Eigen::RowVectorXd::Zero(2);
  EXPECT_NEAR(frechet_distance(mu, a, mu, b), a.trace() + b.trace() - 2.0 * cross, 1e-10);
}

TEST(Metrics, RPrecisionOfExactMatchesIsOne) {
  std::mt19937_64 random(5);
  const EmbeddingMatrix x = random_rows(64, 8, &random);
  const std::vector<double> r = r_precision(x, x, 32, 3);
  ASSERT_EQ(r.size(), 3u);
  EXPECT_DOUBLE_EQ(r[0], 1.0);
  EXPECT_DOUBLE_EQ(r[2], 1.0);
}

TEST(Metrics, RPrecisionOnConstructedLineRanksOwnMotionSecond) {
  // Motions at 0, 1, ..., 31 on a line; text i at i + 0.6 is nearer motion i + 1 (0.4) than
  // its own (0.6), except the last one, which has no right neighbour: top-1 = 1/32, top-2 = 1.
  EmbeddingMatrix motion(32, 1), text(32, 1);
  for (int i = 0; i < 32; ++i) {
    motion(i, 0) = i;
    text(i, 0) = i + 0.6;
  }
  const std::vector<double> r = r_precision(text, motion, 32, 3);
  EXPECT_DOUBLE_EQ(r[0], 1.0 / 32.0);
  EXPECT_DOUBLE_EQ(r[1], 1.0);
  EXPECT_DOUBLE_EQ(r[2], 1.0);
}

TEST(Metrics, RPrecisionDropsThePartialBatchAndRanksInsideEachBatch) {
  // 70 rows: two full batches of 32 (the last 6, placed far away, are dropped). Batch 1 matches
  // exactly; batch 2 has each text at the next motion's position.
  EmbeddingMatrix motion(70, 1), text(70, 1);
  for (int i = 0; i < 70; ++i) {
    motion(i, 0) = i;
    text(i, 0) = i < 32 ? i : (i >= 64 ? -1000.0 : i + 1.0);
  }
  // Batch 2, text i = i + 1: distances 0 to motion i + 1, 1 to i and i + 2 (tie: i wins, lower
  // row), so own motion is second; the batch's last text (i = 63, at 64) has only i -> first.
  const std::vector<double> r = r_precision(text, motion, 32, 3);
  EXPECT_DOUBLE_EQ(r[0], (32.0 + 1.0) / 64.0);
  EXPECT_DOUBLE_EQ(r[1], 1.0);
}

TEST(Metrics, MatchingScoreIsMeanPairDistance) {
  EmbeddingMatrix text(2, 2), motion(2, 2);
  text << 0, 0, 1, 1;
  motion << 3, 4, 1, 2;  // distances 5 and 1
  EXPECT_DOUBLE_EQ(matching_score(text, motion), 3.0);
}

TEST(Metrics, DiversityOfConstantSetIsZero) {
  EmbeddingMatrix x = EmbeddingMatrix::Constant(400, 3, 2.5);
  std::mt19937_64 random(6);
  EXPECT_DOUBLE_EQ(diversity(x, 300, &random), 0.0);
}

TEST(Metrics, IndexPairsAreTwoDrawsWithoutReplacement) {
  std::mt19937_64 random(7);
  const auto pairs = draw_index_pairs(50, 50, &random);
  std::vector<int> first_seen(50, 0), second_seen(50, 0);
  for (const auto& [a, b] : pairs) {
    ++first_seen[a];
    ++second_seen[b];
  }
  for (int i = 0; i < 50; ++i) {
    EXPECT_EQ(first_seen[i], 1);
    EXPECT_EQ(second_seen[i], 1);
  }
  std::mt19937_64 again(7);
  EXPECT_EQ(draw_index_pairs(50, 50, &again), pairs);
}

TEST(Metrics, DiversityOfTwoClustersIsTheShareOfCrossPairsTimesTheirDistance) {
  // Rows 0..9 at 0, rows 10..19 at (3, 4): a pair's distance is 5 across clusters, else 0.
  EmbeddingMatrix x = EmbeddingMatrix::Zero(20, 2);
  for (int i = 10; i < 20; ++i) x.row(i) << 3.0, 4.0;
  std::mt19937_64 random(8), replay(8);
  const double d = diversity(x, 15, &random);
  int cross = 0;
  for (const auto& [a, b] : draw_index_pairs(20, 15, &replay)) cross += (a < 10) != (b < 10);
  EXPECT_DOUBLE_EQ(d, 5.0 * cross / 15.0);
  EXPECT_GT(cross, 0);
}

TEST(Metrics, MultimodalityMeasuresSpreadWithinEachText) {
  // Text 0's generations all equal (spread 0); text 1's split between two points 2 apart, so
  // a pair contributes 2 when it crosses the split and 0 otherwise.
  std::vector<EmbeddingMatrix> g(2, EmbeddingMatrix::Zero(30, 2));
  std::mt19937_64 random(9);
  EXPECT_DOUBLE_EQ(multimodality(g, 10, &random), 0.0);
  g[1] = EmbeddingMatrix::Zero(30, 2);
  for (int i = 15; i < 30; ++i) g[1](i, 0) = 2.0;
  std::mt19937_64 run(10), replay(10);
  const double m = multimodality(g, 10, &run);
  draw_index_pairs(30, 10, &replay);  // text 0's pairs (all distance 0)
  int cross = 0;
  for (const auto& [a, b] : draw_index_pairs(30, 10, &replay)) cross += (a < 15) != (b < 15);
  EXPECT_DOUBLE_EQ(m, 2.0 * cross / 20.0);
}

TEST(Metrics, RepetitionSummaryIsMeanAndPopulationConfidenceInterval) {
  const MetricSummary s = summarize_repetitions({1.0, 2.0, 3.0, 4.0});
  EXPECT_DOUBLE_EQ(s.mean, 2.5);
  // population std = sqrt(1.25); 1.96 * sqrt(1.25) / 2
  EXPECT_NEAR(s.confidence95, 1.96 * std::sqrt(1.25) / 2.0, 1e-12);
  EXPECT_EQ(s.repetitions, 4);
}

}  // namespace
}  // namespace t2mx::eval

namespace t2mx::eval {
namespace {

TEST(DistinctCaptionOrder, NoBatchHoldsACaptionTwiceAndNoRowAppearsTwice) {
  std::vector<std::string> captions;
  for (int i = 0; i < 100; ++i) captions.push_back("caption " + std::to_string(i % 40));
  std::mt19937_64 random(3);
  const std::vector<int> order = distinct_caption_order(captions, 32, &random);
  ASSERT_EQ(order.size() % 32, 0u);
  EXPECT_GE(order.size(), 64u);  // 40 distinct captions, 2-3 copies each: at least two batches
  EXPECT_EQ(std::set<int>(order.begin(), order.end()).size(), order.size());
  for (std::size_t b = 0; b < order.size(); b += 32) {
    std::set<std::string> held;
    for (std::size_t i = b; i < b + 32; ++i) held.insert(captions[order[i]]);
    EXPECT_EQ(held.size(), 32u) << "batch " << b / 32;
  }
  std::mt19937_64 again(3);
  EXPECT_EQ(distinct_caption_order(captions, 32, &again), order);
}

TEST(DistinctCaptionOrder, WithFewerDistinctCaptionsThanABatchEveryRowIsLeftOver) {
  const std::vector<std::string> captions(50, "the same caption");
  std::mt19937_64 random(1);
  EXPECT_TRUE(distinct_caption_order(captions, 32, &random).empty());
}

}  // namespace
}  // namespace t2mx::eval
