#include "maxinfo/deep/nets/replay_buffer.hpp"

#include <torch/serialize/archive.h>
#include <torch/types.h>
#include <limits>

#include <cmath>
#include <string>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::deep {

namespace {

// Values as a float32 CPU row, checked for size and finiteness.
torch::Tensor checked_row(std::span<const double> values, std::int64_t dim, const char* what) {
  if (static_cast<std::int64_t>(values.size()) != dim) {
    fail(std::string("ReplayBuffer::add: ") + what + " has " + std::to_string(values.size()) +
         " entries, expected " + std::to_string(dim));
  }
  torch::Tensor row = torch::empty({dim}, torch::kFloat32);
  float* out = row.data_ptr<float>();
  for (std::int64_t i = 0; i < dim; ++i) {
    if (!std::isfinite(values[i])) {
      fail(std::string("ReplayBuffer::add: ") + what + "[" + std::to_string(i) + "] is not finite");
    }
    if (std::abs(values[i]) > std::numeric_limits<float>::max()) {
      fail(std::string("ReplayBuffer::add: ") + what + "[" + std::to_string(i) +
           "] = " + core::format_double(values[i]) + " is not finite in the buffer's float32");
    }
    out[i] = static_cast<float>(values[i]);
  }
  return row;
}

// One int64 counter as a tensor, for the archive.
torch::Tensor counter(std::int64_t v) {
  return torch::tensor({v}, torch::kInt64);
}

}  // namespace

ReplayBuffer::ReplayBuffer(std::int64_t capacity, std::int64_t obs_dim, std::int64_t act_dim,
                           c10::Device device)
    : capacity_(capacity), obs_dim_(obs_dim), act_dim_(act_dim), device_(device) {
  if (capacity <= 0 || obs_dim <= 0 || act_dim <= 0) {
    usage_fail("ReplayBuffer: capacity, obs_dim and act_dim must be positive");
  }
  const auto opts = torch::TensorOptions().dtype(torch::kFloat32).device(device);
  // Zero-filled rather than empty so the whole allocation is touched up front: a buffer too big
  // for memory fails here, not hours into a run.
  obs_ = torch::zeros({capacity, obs_dim}, opts);
  action_ = torch::zeros({capacity, act_dim}, opts);
  reward_ = torch::zeros({capacity}, opts);
  next_obs_ = torch::zeros({capacity, obs_dim}, opts);
  terminated_ = torch::zeros({capacity}, opts);
}

void ReplayBuffer::add(std::span<const double> obs, std::span<const double> action, double reward,
                       std::span<const double> next_obs, bool terminated) {
  if (!std::isfinite(reward)) fail("ReplayBuffer::add: reward is not finite");
  if (std::abs(reward) > std::numeric_limits<float>::max()) {
    fail("ReplayBuffer::add: reward = " + core::format_double(reward) +
         " is not finite in the buffer's float32");
  }
  const torch::Tensor o = checked_row(obs, obs_dim_, "obs");
  const torch::Tensor a = checked_row(action, act_dim_, "action");
  const torch::Tensor n = checked_row(next_obs, obs_dim_, "next_obs");
  obs_[next_].copy_(o);
  action_[next_].copy_(a);
  next_obs_[next_].copy_(n);
  reward_[next_].fill_(reward);
  terminated_[next_].fill_(terminated ? 1.0 : 0.0);
  next_ = (next_ + 1) % capacity_;
  size_ = std::min(size_ + 1, capacity_);
  ++total_;
}

TransitionBatch ReplayBuffer::sample(std::int64_t batch, core::Rng& rng) const {
  if (size_ == 0) fail("ReplayBuffer::sample: the buffer is empty");
  if (batch <= 0) fail("ReplayBuffer::sample: batch must be positive");
  torch::Tensor rows = torch::empty({batch}, torch::kInt64);
  auto* r = rows.data_ptr<std::int64_t>();
  for (std::int64_t i = 0; i < batch; ++i) {
    r[i] = static_cast<std::int64_t>(core::uniform_index(rng, static_cast<std::size_t>(size_)));
  }
  return gather(rows);
}

TransitionBatch ReplayBuffer::gather(const at::Tensor& rows) const {
  const torch::Tensor idx = rows.to(device_, torch::kInt64);
  return {obs_.index_select(0, idx), action_.index_select(0, idx), reward_.index_select(0, idx),
          next_obs_.index_select(0, idx), terminated_.index_select(0, idx)};
}

void ReplayBuffer::save(torch::serialize::OutputArchive& archive) const {
  // Only the filled rows: a checkpoint early in a run stays small.
  archive.write("replay/obs", obs_.narrow(0, 0, size_).cpu());
  archive.write("replay/action", action_.narrow(0, 0, size_).cpu());
  archive.write("replay/reward", reward_.narrow(0, 0, size_).cpu());
  archive.write("replay/next_obs", next_obs_.narrow(0, 0, size_).cpu());
  archive.write("replay/terminated", terminated_.narrow(0, 0, size_).cpu());
  archive.write("replay/counters",
                torch::cat({counter(capacity_), counter(size_), counter(next_), counter(total_)}));
}

void ReplayBuffer::load(torch::serialize::InputArchive& archive) {
  torch::Tensor counters;
  archive.read("replay/counters", counters);
  if (counters.numel() != 4 || counters[0].item<std::int64_t>() != capacity_) {
    fail("ReplayBuffer::load: the saved buffer has a different capacity");
  }
  const std::int64_t size = counters[1].item<std::int64_t>();
  const std::int64_t next = counters[2].item<std::int64_t>();
  const std::int64_t total = counters[3].item<std::int64_t>();
  if (size < 0 || size > capacity_ || next < 0 || next >= capacity_ || total < size) {
    fail("ReplayBuffer::load: inconsistent saved counters");
  }
  struct Field {
    const char* key;
    torch::Tensor* storage;
  };
  for (Field f : {Field{"replay/obs", &obs_}, Field{"replay/action", &action_},
                  Field{"replay/reward", &reward_}, Field{"replay/next_obs", &next_obs_},
                  Field{"replay/terminated", &terminated_}}) {
    torch::Tensor saved;
    archive.read(f.key, saved);
    auto expected = f.storage->sizes().vec();
    expected[0] = size;
    if (!saved.sizes().equals(expected)) {
      fail(std::string("ReplayBuffer::load: ") + f.key + " has a different shape");
    }
    f.storage->narrow(0, 0, size).copy_(saved);
  }
  size_ = size;
  next_ = next;
  total_ = total;
}

}  // namespace maxinfo::deep
