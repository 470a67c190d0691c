#pragma once

// A fixed-capacity ring buffer of transitions in preallocated float32 tensors, sampled uniformly
// with replacement (as the official code's ReplayBuffer.sample) from a core::Rng stream, so a
// run's batches depend only on its seed.

#include <ATen/core/Tensor.h>
#include <c10/core/Device.h>

#include <cstdint>
#include <span>

#include "maxinfo/core/rng.hpp"

namespace torch::serialize {
class OutputArchive;
class InputArchive;
}  // namespace torch::serialize

namespace maxinfo::deep {

// A batch of transitions, all on the buffer's device.
struct TransitionBatch {
  at::Tensor obs;         // [B, obs_dim]
  at::Tensor action;      // [B, act_dim]
  at::Tensor reward;      // [B]
  at::Tensor next_obs;    // [B, obs_dim]
  at::Tensor terminated;  // [B], 1 for a true end (mask 0), 0 otherwise (truncation included)
};

// Ring buffer: once full, each add overwrites the oldest transition.
class ReplayBuffer {
 public:
  // Allocates capacity transitions on device; UsageError unless all sizes are positive.
  ReplayBuffer(std::int64_t capacity, std::int64_t obs_dim, std::int64_t act_dim,
               c10::Device device = c10::Device(c10::kCPU));

  // Stores one transition. Only termination is stored: a truncated episode's last transition
  // must still bootstrap, so the caller passes terminated = false for it. Error on a wrong size
  // or a non-finite value.
  void add(std::span<const double> obs, std::span<const double> action, double reward,
           std::span<const double> next_obs, bool terminated);
  // batch transitions drawn uniformly with replacement by core::uniform_index on rng; Error when
  // empty or batch <= 0.
  TransitionBatch sample(std::int64_t batch, core::Rng& rng) const;
  // The transitions at the given rows (each in [0, size())), in that order.
  TransitionBatch gather(const at::Tensor& rows) const;

  // Transitions held (at most capacity()).
  std::int64_t size() const { return size_; }
  // Maximum transitions held.
  std::int64_t capacity() const { return capacity_; }
  // The row the next add() writes.
  std::int64_t next_row() const { return next_; }
  // Transitions added since construction (or since the state that load() restored).
  std::int64_t total_added() const { return total_; }

  // Writes the stored rows and counters under "replay/" into archive (for checkpoints).
  void save(torch::serialize::OutputArchive& archive) const;
  // Restores what save() wrote; Error when the shapes differ from this buffer's.
  void load(torch::serialize::InputArchive& archive);

 private:
  std::int64_t capacity_, obs_dim_, act_dim_;
  c10::Device device_;
  at::Tensor obs_, action_, reward_, next_obs_, terminated_;
  std::int64_t size_ = 0;   // rows filled
  std::int64_t next_ = 0;   // row of the next write
  std::int64_t total_ = 0;  // adds ever made
};

}  // namespace maxinfo::deep
