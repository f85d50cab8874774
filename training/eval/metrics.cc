// Guo et al. 2022's metrics on embedding matrices (metrics.h).
#include "training/eval/metrics.h"

#include <algorithm>
#include <cassert>
#include <cmath>
#include <numeric>
#include <set>
#include <string_view>

namespace t2mx::eval {

Eigen::MatrixXd symmetric_psd_sqrt(const Eigen::MatrixXd& a) {
  const Eigen::MatrixXd symmetric = 0.5 * (a + a.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(symmetric);
  const Eigen::VectorXd roots = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return solver.eigenvectors() * roots.asDiagonal() * solver.eigenvectors().transpose();
}

Eigen::RowVectorXd row_mean(const EmbeddingMatrix& x) {
  return x.colwise().mean();
}

Eigen::MatrixXd row_covariance(const EmbeddingMatrix& x) {
  assert(x.rows() >= 2);
  const Eigen::MatrixXd centred = x.rowwise() - row_mean(x);
  return centred.transpose() * centred / static_cast<double>(x.rows() - 1);
}

double frechet_distance(const Eigen::RowVectorXd& mu1, const Eigen::MatrixXd& sigma1,
                        const Eigen::RowVectorXd& mu2, const Eigen::MatrixXd& sigma2) {
  const Eigen::MatrixXd root1 = symmetric_psd_sqrt(sigma1);
  const Eigen::MatrixXd inner = root1 * sigma2 * root1;
  // tr((S1 S2)^(1/2)) = sum of sqrt of the eigenvalues of S1^(1/2) S2 S1^(1/2) (similar matrices).
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(0.5 * (inner + inner.transpose()),
                                                        Eigen::EigenvaluesOnly);
  const double trace_cross = solver.eigenvalues().cwiseMax(0.0).cwiseSqrt().sum();
  const double mean_term = (mu1 - mu2).squaredNorm();
  return mean_term + sigma1.trace() + sigma2.trace() - 2.0 * trace_cross;
}

double fid(const EmbeddingMatrix& real, const EmbeddingMatrix& generated) {
  return frechet_distance(row_mean(real), row_covariance(real), row_mean(generated),
                          row_covariance(generated));
}

std::vector<double> r_precision(const EmbeddingMatrix& text, const EmbeddingMatrix& motion,
                                int batch_size, int top_k) {
  assert(text.rows() == motion.rows() && text.cols() == motion.cols());
  std::vector<double> hits(static_cast<std::size_t>(std::max(top_k, 0)), 0.0);
  const Eigen::Index batches = batch_size > 0 ? text.rows() / batch_size : 0;
  if (batches == 0 || top_k <= 0) return hits;
  for (Eigen::Index b = 0; b < batches; ++b) {
    const Eigen::Index base = b * batch_size;
    for (int i = 0; i < batch_size; ++i) {
      const double own = (text.row(base + i) - motion.row(base + i)).norm();
      // Rank of motion i in a stable ascending sort of the distances.
      int rank = 0;
      for (int j = 0; j < batch_size; ++j) {
        if (j == i) continue;
        const double d = (text.row(base + i) - motion.row(base + j)).norm();
        if (d < own || (d == own && j < i)) ++rank;
      }
      for (int k = rank; k < top_k; ++k) hits[static_cast<std::size_t>(k)] += 1.0;
    }
  }
  const double total = static_cast<double>(batches * batch_size);
  for (double& h : hits) h /= total;
  return hits;
}

double matching_score(const EmbeddingMatrix& text, const EmbeddingMatrix& motion) {
  assert(text.rows() == motion.rows() && text.cols() == motion.cols());
  if (text.rows() == 0) return 0.0;
  return (text - motion).rowwise().norm().mean();
}

namespace {

// The first `count` entries of a uniformly random permutation of [0, n) (partial Fisher-Yates).
std::vector<int> choose_without_replacement(int n, int count, std::mt19937_64* random) {
  std::vector<int> pool(static_cast<std::size_t>(n));
  std::iota(pool.begin(), pool.end(), 0);
  for (int i = 0; i < count; ++i) {
    std::uniform_int_distribution<int> pick(i, n - 1);
    std::swap(pool[static_cast<std::size_t>(i)], pool[static_cast<std::size_t>(pick(*random))]);
  }
  pool.resize(static_cast<std::size_t>(count));
  return pool;
}

}  // namespace

std::vector<std::pair<int, int>> draw_index_pairs(int n, int count, std::mt19937_64* random) {
  assert(count <= n);
  const std::vector<int> first = choose_without_replacement(n, count, random);
  const std::vector<int> second = choose_without_replacement(n, count, random);
  std::vector<std::pair<int, int>> pairs;
  pairs.reserve(first.size());
  for (std::size_t i = 0; i < first.size(); ++i) pairs.emplace_back(first[i], second[i]);
  return pairs;
}

double mean_pair_distance(const EmbeddingMatrix& a, const EmbeddingMatrix& b,
                          const std::vector<std::pair<int, int>>& pairs) {
  if (pairs.empty()) return 0.0;
  double sum = 0.0;
  for (const auto& [i, j] : pairs) sum += (a.row(i) - b.row(j)).norm();
  return sum / static_cast<double>(pairs.size());
}

double diversity(const EmbeddingMatrix& motion, int times, std::mt19937_64* random) {
  const int n = static_cast<int>(motion.rows());
  const auto pairs = draw_index_pairs(n, std::min(times, n), random);
  return mean_pair_distance(motion, motion, pairs);
}

double multimodality(const std::vector<EmbeddingMatrix>& generations, int times,
                     std::mt19937_64* random) {
  double sum = 0.0;
  std::size_t count = 0;
  for (const EmbeddingMatrix& g : generations) {
    const int n = static_cast<int>(g.rows());
    const auto pairs = draw_index_pairs(n, std::min(times, n), random);
    for (const auto& [i, j] : pairs) sum += (g.row(i) - g.row(j)).norm();
    count += pairs.size();
  }
  return count == 0 ? 0.0 : sum / static_cast<double>(count);
}

MetricSummary summarize_repetitions(const std::vector<double>& values) {
  MetricSummary s;
  s.repetitions = static_cast<int>(values.size());
  if (values.empty()) return s;
  const double n = static_cast<double>(values.size());
  s.mean = std::accumulate(values.begin(), values.end(), 0.0) / n;
  double squares = 0.0;
  for (double v : values) squares += (v - s.mean) * (v - s.mean);
  s.confidence95 = 1.96 * std::sqrt(squares / n) / std::sqrt(n);
  return s;
}

std::vector<int> distinct_caption_order(const std::vector<std::string>& captions, int batch_size,
                                        std::mt19937_64* random) {
  std::vector<int> pending(captions.size());
  for (std::size_t i = 0; i < pending.size(); ++i) pending[i] = static_cast<int>(i);
  std::shuffle(pending.begin(), pending.end(), *random);
  std::vector<int> order;
  order.reserve(pending.size());
  while (static_cast<int>(pending.size()) >= batch_size && batch_size > 0) {
    std::vector<int> batch, rest;
    std::set<std::string_view> held;
    for (const int row : pending) {
      const std::string_view caption = captions[static_cast<std::size_t>(row)];
      if (static_cast<int>(batch.size()) < batch_size && held.insert(caption).second) {
        batch.push_back(row);
      } else {
        rest.push_back(row);
      }
    }
    if (static_cast<int>(batch.size()) < batch_size) break;  // too few distinct captions left
    order.insert(order.end(), batch.begin(), batch.end());
    pending = std::move(rest);
  }
  return order;
}

EmbeddingMatrix select_rows(const EmbeddingMatrix& x, const std::vector<int>& order) {
  EmbeddingMatrix out(static_cast<Eigen::Index>(order.size()), x.cols());
  for (std::size_t i = 0; i < order.size(); ++i)
    out.row(static_cast<Eigen::Index>(i)) = x.row(order[i]);
  return out;
}

}  // namespace t2mx::eval
