#include "maxinfo/deep/nets/running_normalizer.hpp"

#include <string>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

RunningNormalizerImpl::RunningNormalizerImpl(std::int64_t dim, double std_floor, double max_count,
                                             c10::Device device)
    : dim_(dim), std_floor_(std_floor), max_count_(max_count) {
  if (dim <= 0) usage_fail("RunningNormalizer: dim must be positive");
  if (!(std_floor > 0.0) || !(max_count > 0.0)) {
    usage_fail("RunningNormalizer: std_floor and max_count must be positive");
  }
  const auto opts = torch::TensorOptions().dtype(torch::kFloat64);
  mean_ = register_buffer("mean", torch::zeros({dim}, opts));
  var_ = register_buffer("var", torch::ones({dim}, opts));
  count_ = register_buffer("count", torch::zeros({}, opts));
  to(device);
}

void RunningNormalizerImpl::update(const torch::Tensor& batch) {
  assign(merged(batch));
}

void RunningNormalizerImpl::assign(const NormalizerStats& stats) {
  torch::NoGradGuard no_grad;
  var_.copy_(stats.var);
  mean_.copy_(stats.mean);
  count_.copy_(stats.count);
}

NormalizerStats RunningNormalizerImpl::merged(const torch::Tensor& batch) const {
  if (batch.dim() != 2 || batch.size(1) != dim_) {
    fail("RunningNormalizer::update: expected a [N, " + std::to_string(dim_) + "] batch");
  }
  const std::int64_t n = batch.size(0);
  torch::NoGradGuard no_grad;
  if (n == 0) return {mean_.clone(), var_.clone(), count_.clone()};
  const torch::Tensor x = batch.detach().to(torch::kFloat64);
  const torch::Tensor batch_mean = x.mean(0);
  const torch::Tensor batch_var = x.var(0, /*unbiased=*/false);
  // Chan et al.'s pooled merge: exact for any split of the data into batches.
  const torch::Tensor n_a = count_;
  const double n_b = static_cast<double>(n);
  const torch::Tensor total = n_a + n_b;
  const torch::Tensor delta = batch_mean - mean_;
  const torch::Tensor new_mean = mean_ + delta * (n_b / total);
  const torch::Tensor m2 = var_ * n_a + batch_var * n_b + delta * delta * (n_a * n_b / total);
  // Before the first batch var_ holds 1 with weight n_a = 0, so that initial value drops out of the
  // pooled merge.
  return {new_mean, m2 / total, torch::clamp_max(total, max_count_)};
}

torch::Tensor RunningNormalizerImpl::stddev() const {
  return torch::clamp_min(torch::sqrt(var_), std_floor_);
}

torch::Tensor RunningNormalizerImpl::normalize(const torch::Tensor& x) const {
  return (x - mean_.to(x.scalar_type())) / stddev().to(x.scalar_type());
}

torch::Tensor RunningNormalizerImpl::normalize(const torch::Tensor& x,
                                               const NormalizerStats& stats) const {
  const torch::Tensor sd = torch::clamp_min(torch::sqrt(stats.var), std_floor_);
  return (x - stats.mean.to(x.scalar_type())) / sd.to(x.scalar_type());
}

torch::Tensor RunningNormalizerImpl::denormalize(const torch::Tensor& x) const {
  return x * stddev().to(x.scalar_type()) + mean_.to(x.scalar_type());
}

double RunningNormalizerImpl::count() const {
  return count_.item<double>();
}

}  // namespace maxinfo::deep
