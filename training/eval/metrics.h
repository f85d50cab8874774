// The evaluation metrics of Guo et al. 2022 (REFERENCE.md "Evaluation protocol"), as used by
// T2M-GPT and T2M-X, computed on plain embedding matrices (one embedding per row) so they are
// testable without LibTorch: R-precision, MM-Dist, FID, Diversity, MultiModality, and the
// mean +- 1.96 std / sqrt(n) summary of repeated evaluations.
//
// Conventions follow Guo et al.'s released evaluator: Euclidean distances; covariance with
// the unbiased (n - 1) normaliser (numpy's np.cov); random pairs drawn as two independent
// draws without replacement (so a pair may join a row with itself); the confidence interval
// uses the population standard deviation (np.std). Randomness comes from a caller's
// std::mt19937_64, so every figure is reproducible from its seed.
//
// All functions are pure: inputs are borrowed for the call, results are returned by value.
#pragma once

#include <cstdint>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace t2mx::eval {

// Rows are samples, columns embedding dimensions.
using EmbeddingMatrix = Eigen::MatrixXd;

// The principal square root of a symmetric positive semi-definite matrix, by symmetric
// eigendecomposition (A = V diag(l) V^T -> V diag(sqrt(max(l, 0))) V^T; eigenvalues below
// zero from rounding are clamped). `a` must be square; its upper triangle is not trusted to
// equal the lower one: it is symmetrised first.
Eigen::MatrixXd symmetric_psd_sqrt(const Eigen::MatrixXd& a);

// Mean (1 x D) and unbiased covariance (D x D) of the rows. Needs at least 2 rows.
Eigen::RowVectorXd row_mean(const EmbeddingMatrix& x);
Eigen::MatrixXd row_covariance(const EmbeddingMatrix& x);

// Frechet distance of two Gaussians:
//   |mu1 - mu2|^2 + tr(S1 + S2 - 2 (S1 S2)^(1/2)),
// with tr((S1 S2)^(1/2)) computed as tr((S1^(1/2) S2 S1^(1/2))^(1/2)), which has the same
// eigenvalues but is symmetric PSD, so only symmetric eigendecompositions are needed.
double frechet_distance(const Eigen::RowVectorXd& mu1, const Eigen::MatrixXd& sigma1,
                        const Eigen::RowVectorXd& mu2, const Eigen::MatrixXd& sigma2);

// FID between two sets of embeddings (same dimension, >= 2 rows each).
double fid(const EmbeddingMatrix& real, const EmbeddingMatrix& generated);

// R-precision: rows are split, in order, into consecutive batches of `batch_size` (a final
// partial batch is dropped, as Guo's data loader does); inside a batch text i is ranked against
// every motion of the batch by Euclidean distance, and counts as a top-k hit when its own motion
// i is among the k nearest (ties broken by row order, as a stable argsort). Returns the hit rate
// for k = 1..top_k over all full batches (zeros when there is no full batch).
// Shuffle the pairs before calling for Guo's random batches.
std::vector<double> r_precision(const EmbeddingMatrix& text, const EmbeddingMatrix& motion,
                                int batch_size = 32, int top_k = 3);

// The rows for r_precision's batches, in an order in which no batch holds two rows with the same
// caption: two equal captions would make two motions equally right for one text, and the ranking
// would then score a coin toss. The rows are shuffled; each batch then takes, in order, the next
// rows whose caption it does not hold yet. Rows that complete no such batch are left out (as
// Guo's loader drops the last partial batch), so the result's size is a multiple of batch_size.
std::vector<int> distinct_caption_order(const std::vector<std::string>& captions, int batch_size,
                                        std::mt19937_64* random);

// The rows of `x` in `order`.
EmbeddingMatrix select_rows(const EmbeddingMatrix& x, const std::vector<int>& order);

// MM-Dist: mean distance between text i and motion i over all rows.
double matching_score(const EmbeddingMatrix& text, const EmbeddingMatrix& motion);

// `count` index pairs (first[i], second[i]): each side an independent draw without
// replacement from [0, n). count <= n.
std::vector<std::pair<int, int>> draw_index_pairs(int n, int count, std::mt19937_64* random);

// Mean distance between rows a[p.first] and b[p.second] over `pairs` (0 for no pairs).
double mean_pair_distance(const EmbeddingMatrix& a, const EmbeddingMatrix& b,
                          const std::vector<std::pair<int, int>>& pairs);

// Diversity: mean distance of min(times, rows) random pairs of rows (Guo: times = 300).
double diversity(const EmbeddingMatrix& motion, int times, std::mt19937_64* random);

// MultiModality: `generations[t]` holds the G embeddings generated for text t (G rows each,
// Guo: 30); per text, `times` pairs of its generations (Guo: 10, drawn as draw_index_pairs),
// mean distance over all texts and pairs.
double multimodality(const std::vector<EmbeddingMatrix>& generations, int times,
                     std::mt19937_64* random);

// A metric over repeated evaluations: mean and the 95 % half-width 1.96 * std / sqrt(n)
// (population std over the n values).
struct MetricSummary {
  double mean = 0.0;
  double confidence95 = 0.0;
  int repetitions = 0;
};
MetricSummary summarize_repetitions(const std::vector<double>& values);

}  // namespace t2mx::eval
