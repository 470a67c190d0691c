#pragma once

// Running per-dimension mean and standard deviation with an exact pooled merge of each batch
// (the official JAX code's Normalizer): std is floored at 1e-3 so a constant dimension does not
// blow up, and the point count is capped (1e6 by default) so late data keeps some weight. The
// statistics are registered buffers, so they are saved and loaded with the module that owns them.

#include <torch/nn/module.h>

#include <cstdint>

namespace maxinfo::deep {

// A normaliser's statistics (float64): what merging a batch yields, before it is adopted.
struct NormalizerStats {
  // Per-dimension mean and variance, float64 [dim], and the capped point count, a float64 scalar.
  torch::Tensor mean, var, count;
};

// Running mean / std of vectors of one width.
class RunningNormalizerImpl : public torch::nn::Module {
 public:
  // dim > 0, std_floor > 0, max_count > 0 (UsageError otherwise); starts at mean 0, std 1, count 0.
  explicit RunningNormalizerImpl(std::int64_t dim, double std_floor = 1e-3, double max_count = 1e6,
                                 c10::Device device = c10::Device(c10::kCPU));
  // Merges the rows of batch [N, dim] into the statistics (no gradient flows back).
  void update(const torch::Tensor& batch);
  // The statistics update(batch) would store, leaving this normaliser unchanged.
  NormalizerStats merged(const torch::Tensor& batch) const;
  // Adopts stats (from merged) as the statistics.
  void assign(const NormalizerStats& stats);
  // (x - mean) / std over the last dimension, in x's dtype.
  torch::Tensor normalize(const torch::Tensor& x) const;
  // normalize(x) under stats instead of the stored statistics.
  torch::Tensor normalize(const torch::Tensor& x, const NormalizerStats& stats) const;
  // x * std + mean over the last dimension, in x's dtype.
  torch::Tensor denormalize(const torch::Tensor& x) const;
  // Running mean, float64 [dim].
  torch::Tensor mean() const { return mean_; }
  // Running std max(sqrt(var), std_floor), float64 [dim].
  torch::Tensor stddev() const;
  // Points merged so far (capped at max_count).
  double count() const;
  // The width.
  std::int64_t dim() const { return dim_; }

 private:
  std::int64_t dim_;
  double std_floor_, max_count_;
  // Kept in float64: the merge subtracts nearby numbers, and these are only dim values each.
  torch::Tensor mean_, var_, count_;
};
TORCH_MODULE(RunningNormalizer);

}  // namespace maxinfo::deep
