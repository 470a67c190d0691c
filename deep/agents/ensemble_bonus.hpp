#pragma once

// The dynamics ensemble as a BonusModel (the information-gain, disagreement and curiosity bonuses
// share its training and checkpoints; each overrides what u is).

#include <torch/torch.h>

#include <memory>
#include <utility>

#include "maxinfo/deep/agents/archive.hpp"
#include "maxinfo/deep/agents/bonus.hpp"

namespace maxinfo::deep {

// An Ensemble as a BonusModel whose u is its information gain; the disagreement bonus overrides
// value().
class EnsembleBonus : public BonusModel {
 public:
  EnsembleBonus(EnsembleOptions options, c10::Device device, std::uint64_t seed) {
    torch::manual_seed(seed);
    ensemble_ = Ensemble(std::move(options), device);
  }

  torch::Tensor value(const torch::Tensor& obs, const torch::Tensor& action) override {
    return ensemble_->information_gain(obs, action);
  }

  std::pair<torch::Tensor, torch::Tensor> value_pair(const torch::Tensor& obs,
                                                     const torch::Tensor& action,
                                                     const torch::Tensor& other) override {
    return ensemble_->information_gain_pair(obs, action, other);
  }

  BonusStep gradient(const TransitionBatch& batch) override {
    EnsembleImpl::PendingStep p =
        ensemble_->train_gradient(batch.obs, batch.action, batch.next_obs, batch.reward);
    return {{p.input, p.output}, p.loss};
  }

  torch::Tensor apply(const BonusStep& step) override {
    return ensemble_->apply_train_step({step.stats.at(0), step.stats.at(1), step.loss});
  }

  void save(torch::serialize::OutputArchive& archive, const std::string& key) const override {
    write_trainable(archive, key, *ensemble_, ensemble_->optimizer());
  }

  void load(torch::serialize::InputArchive& archive, const std::string& key) override {
    read_trainable(archive, key, *ensemble_, ensemble_->optimizer());
  }

  // The ensemble.
  Ensemble& ensemble() { return ensemble_; }

 protected:
  Ensemble ensemble_{nullptr};
};

// The maker of an ensemble bonus of options (sized from the environment).
template <class Model>
BonusMaker ensemble_maker(EnsembleOptions options) {
  return [options](std::int64_t obs_dim, std::int64_t act_dim, c10::Device device,
                   std::uint64_t seed) -> std::unique_ptr<BonusModel> {
    EnsembleOptions sized = options;
    sized.obs_dim = obs_dim;
    sized.act_dim = act_dim;
    return std::make_unique<Model>(sized, device, seed);
  };
}

}  // namespace maxinfo::deep
