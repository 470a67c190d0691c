#pragma once

// Exploration bonuses by name (the config's agent.bonus), on one core::Registry. A bonus is the
// raw intrinsic signal u and the model that learns it (docs/theory.md §5): the information gain
// of the dynamics ensemble, its disagreement, a forward model's error (curiosity), random network
// distillation. How u enters an agent (β · standardised u in SAC's soft value, or alone as the
// intrinsic learner's reward) is the agent's business, not the bonus's. Each bonus's file holds
// its model, its options (core::OptionSchema) and its entry; bonus_registry.cpp lists the
// built-in ones, any other bonus registers itself with register_bonus.

#include <c10/core/Device.h>
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>
#include <torch/types.h>

#include <cstdint>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/nets/ensemble.hpp"
#include "maxinfo/deep/nets/fused_adam.hpp"
#include "maxinfo/deep/nets/replay_buffer.hpp"
#include "maxinfo/deep/nets/running_normalizer.hpp"

namespace maxinfo::deep {

// The first half of one training step of a bonus model: the statistics its normalisers would
// adopt and the loss before the step; the gradients sit in the parameters' grad fields.
struct BonusStep {
  std::vector<NormalizerStats> stats;  // the model's own order
  torch::Tensor loss;                  // detached scalar
};

// A bonus's model: its signal u and how it learns. Not thread-safe, except that gradient() only
// reads the model, so it may run beside value() on another thread (BonusSacAgent does).
class BonusModel {
 public:
  virtual ~BonusModel() = default;
  // u(s, a) per row, [B], differentiable in action. Only for bonuses whose BonusInfo.transition
  // is false (the others are defined on stored transitions alone).
  virtual torch::Tensor value(const torch::Tensor& obs, const torch::Tensor& action) = 0;
  // u(s, a) and u(s, a_other), [B] each; only the first is differentiable. The default is two
  // value() calls; a model may compute both in one pass.
  virtual std::pair<torch::Tensor, torch::Tensor> value_pair(const torch::Tensor& obs,
                                                             const torch::Tensor& action,
                                                             const torch::Tensor& other_action);
  // u at the batch's stored transitions, [B], no gradient (ε-MaxInfoSAC's intrinsic reward). The
  // default is value(batch.obs, batch.action).
  virtual torch::Tensor transition_value(const TransitionBatch& batch);
  // The first half of one training step on batch (see BonusModel's thread note).
  virtual BonusStep gradient(const TransitionBatch& batch) = 0;
  // The second half: adopts step's statistics and takes the optimiser step; returns step.loss.
  virtual torch::Tensor apply(const BonusStep& step) = 0;
  // Writes the networks, optimiser and statistics under key.
  virtual void save(torch::serialize::OutputArchive& archive, const std::string& key) const = 0;
  // Restores what save() wrote; Error on a shape mismatch.
  virtual void load(torch::serialize::InputArchive& archive, const std::string& key) = 0;
};

// A BonusModel whose state is one module (its networks and normalisers) and one Adam: apply()
// adopts step.stats into normalizers_ in order and steps the optimiser; save and load write both.
class ModuleBonus : public BonusModel {
 public:
  torch::Tensor apply(const BonusStep& step) override;
  void save(torch::serialize::OutputArchive& archive, const std::string& key) const override;
  void load(torch::serialize::InputArchive& archive, const std::string& key) override;

 protected:
  // Set by the derived constructor: the module, the optimiser of its trained part, and the
  // normalisers in the order gradient() fills BonusStep.stats.
  std::shared_ptr<torch::nn::Module> module_;
  std::unique_ptr<FusedAdam> optimizer_;
  std::vector<RunningNormalizer> normalizers_;
};

// What `maxinfo list bonuses` says of a bonus, and how agents treat it.
struct BonusInfo {
  std::string name{}, description{};
  // True when u needs the observed s' and r (curiosity): it is then defined on stored transitions
  // only, so SAC takes it as a reward term and β cannot be tuned against a target policy.
  bool transition = false;
  std::string value_column = "bonus";      // train.csv's column of the mean u
  std::string loss_column = "bonus_loss";  // train.csv's column of the model's loss
  std::vector<std::string> keys{};         // the agent.* keys it reads (from its options)
};

// Builds a bonus model for an environment's dimensions: (obs_dim, act_dim, device, seed).
using BonusMaker = std::function<std::unique_ptr<BonusModel>(std::int64_t, std::int64_t,
                                                             c10::Device, std::uint64_t)>;

// A parsed bonus: what it is and a maker holding its typed options.
struct BonusSpec {
  BonusInfo info;
  BonusMaker make;
};

// One registry entry: what the bonus is, the agent.* options it reads, and one parse of the
// resolved agent block (UsageError naming a bad key) into a maker.
struct BonusEntry {
  BonusInfo info;  // its keys are filled in from options on registration
  std::vector<core::OptionDoc> options{};
  std::function<BonusMaker(const YAML::Node& agent)> parse{};
};

// Adds a bonus (from a static initialiser of its file, as register_agent). Error (a program's
// mistake) when the name is empty or taken or parse is empty. Returns true.
bool register_bonus(BonusEntry entry);

// The entry named name, or nullptr.
const BonusEntry* find_bonus(const std::string& name);

// Every registered bonus: the built-ins first, then in registration order.
std::vector<BonusInfo> bonus_infos();

// The agent.bonus key, then every bonus's options once (the first declaration of a key kept):
// what a bonus-taking agent reads besides its own keys.
std::vector<core::OptionDoc> bonus_options();

// The bonus agent.bonus names in the resolved agent block (null: information-gain), parsed
// through its entry; UsageError "config key 'agent.bonus': unknown bonus ..." (the Registry's
// wording) or naming the key of a bad value.
BonusSpec parse_bonus(const YAML::Node& agent);

// The information-gain bonus of typed ensemble options, for agents built in code.
BonusSpec information_gain_bonus(EnsembleOptions ensemble = {});

// The agent block's ensemble.{members, hidden, learning_rate, noise_std}, declared once; the
// bonuses on a dynamics ensemble (information-gain, disagreement) include them (obs_dim, act_dim
// are left 0: the maker sets them from the environment).
const core::OptionSchema<EnsembleOptions>& ensemble_options();

}  // namespace maxinfo::deep
