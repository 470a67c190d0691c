#pragma once

// Adam (Kingma and Ba 2015) with torch.optim.Adam's exact update rule (bias-corrected moments,
// eps added to sqrt(v̂)), but one fused pass per parameter over raw memory on the CPU instead of
// seven dispatched tensor operations: for SAC's small networks the dispatch and the extra passes
// were a measurable share of an update (git history of docs/performance.md). Other devices use
// tensor ops.

#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <torch/types.h>

#include <cstdint>
#include <vector>

namespace maxinfo::deep {

// Adam's hyperparameters: torch's defaults except the learning rate (torch's is 1e-3).
struct AdamSettings {
  // The step size (> 0).
  double learning_rate = 3e-4;
  // The first moment's decay, in [0, 1).
  double beta1 = 0.9;
  // The second moment's decay, in [0, 1).
  double beta2 = 0.999;
  // Added to sqrt(v̂) (> 0).
  double eps = 1e-8;
};

// Adam over a fixed list of float32 parameters; their gradients are read from .grad().
class FusedAdam {
 public:
  // Error unless every parameter is a float32 tensor that requires gradients, and the settings
  // are valid (learning rate > 0, betas in [0, 1), eps > 0).
  FusedAdam(std::vector<torch::Tensor> params, AdamSettings settings);
  // Drops every parameter's gradient (set to none: the next backward writes it fresh).
  void zero_grad();
  // One Adam step for every parameter with a defined gradient (others are left as they are and,
  // as in torch, their own step count, which drives the bias correction, does not advance).
  void step();
  // The number of step() calls.
  std::int64_t steps() const { return steps_; }
  // The settings it was built with.
  const AdamSettings& settings() const { return settings_; }
  // Writes the step counts and both moment estimates.
  void save(torch::serialize::OutputArchive& archive) const;
  // Restores what save wrote; Error when the shapes do not match this optimiser's parameters.
  void load(torch::serialize::InputArchive& archive);

 private:
  std::vector<torch::Tensor> params_, exp_avg_, exp_avg_sq_;
  std::vector<std::int64_t> param_steps_;  // steps that updated each parameter
  AdamSettings settings_;
  std::int64_t steps_ = 0;
};

}  // namespace maxinfo::deep
