#pragma once

// Soft actor-critic (Haarnoja et al. 2018, with the official MaxInfoRL code's defaults,
// docs/theory.md §5), written so exploration bonuses plug in rather than being copied in:
//   critic target  y = r + γ (1 − d) [min_i Q̄_i(s', a') − α log π(a'|s') + b̄(s', a')],  a' ~
//   π(·|s') actor loss     E[α log π(a|s) − b(s, a) − min_i Q_i(s, a)],  a ~ π by
//   reparameterisation α loss         log α · (H(π) − H̄),  H̄ = −|A|
// where b is an ExplorationBonus (none for plain SAC; β·IG for MaxInfoSAC).

#include <ATen/core/Generator.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/option_schema.hpp"

#include "maxinfo/core/temperature.hpp"
#include "maxinfo/deep/agents/agent.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/nets/fused_adam.hpp"
#include "maxinfo/deep/nets/tanh_gaussian_actor.hpp"
#include "maxinfo/deep/nets/twin_critic.hpp"

namespace maxinfo::deep {

// SAC's settings, and the sac agent's options; the defaults are the official code's (jaxrl
// dmc_small / SB3), and sac_options() declares them as config keys.
struct SacSettings {
  std::vector<std::int64_t> hidden{256, 256};  // actor and critic hidden widths (ReLU)
  double learning_rate = 3e-4;                 // Adam, actor, critic and α
  double gamma = 0.99;                         // discount
  double tau = 0.005;                          // Polyak rate of the target critic
  double initial_alpha = 1.0;                  // α at the start
  bool tune_alpha = true;                      // false: α stays initial_alpha
  double target_entropy = 0.0;                 // H̄; used only when target_entropy_auto is false
  bool target_entropy_auto = true;             // H̄ = −|A|
};

// SAC's keys of the agent block, declared once (hidden, learning_rate, gamma, tau,
// alpha: {initial, tune}, target_entropy: auto|x); every SAC-family agent's schema includes them.
const core::OptionSchema<SacSettings>& sac_options();

// sac_options().parse(agent, "agent"): bad values throw UsageError naming the key.
SacSettings parse_sac_settings(const YAML::Node& agent);

// A term added to SAC's soft value: b̄(s', a') in the critic target and b(s, a) in the actor loss,
// or, for a bonus defined on stored transitions only, b(s, a, s') added to the reward. Each
// returns an undefined tensor where the bonus has no such term.
class ExplorationBonus {
 public:
  virtual ~ExplorationBonus() = default;
  // The (weighted) bonus of the batch's stored transitions, [B], added to r; no gradient.
  virtual torch::Tensor reward_bonus(const TransitionBatch&) { return {}; }
  // The (weighted) bonus at next states and actions sampled from π, [B]; no gradient.
  virtual torch::Tensor target_bonus(const torch::Tensor& next_obs,
                                     const torch::Tensor& next_action) = 0;
  // The (weighted) bonus at states and reparameterised actions, [B], differentiable in action.
  virtual torch::Tensor actor_bonus(const torch::Tensor& obs, const torch::Tensor& action) = 0;
};

// What one SacLearner::update measured (detached scalars; converted on demand).
struct SacStepStats {
  // The critic and actor losses, the batch mean of Q_1 and the entropy estimate −mean log π.
  torch::Tensor critic_loss, actor_loss, q_mean, entropy;
  // The α this step used (its value before the step's own α update).
  double alpha = 0.0;
};

// The SAC learner: actor, twin critic with its Polyak target, their optimisers and α.
class SacLearner {
 public:
  // Builds the networks on device, initialised from seed (torch's generator is seeded here).
  SacLearner(std::int64_t obs_dim, std::int64_t act_dim, SacSettings settings, c10::Device device,
             std::uint64_t seed);

  // One critic step, Polyak target update, actor step and α step on batch, with bonus (may be
  // null) added to the soft value.
  SacStepStats update(const TransitionBatch& batch, ExplorationBonus* bonus);
  // a ~ π(·|obs) for obs [B, obs_dim], no gradient, drawn from this learner's generator.
  torch::Tensor sample_action(const torch::Tensor& obs);
  // tanh(mean(obs)), no gradient.
  torch::Tensor deterministic_action(const torch::Tensor& obs);

  // Writes the learner's state under prefix.
  void save(torch::serialize::OutputArchive& archive, const std::string& prefix) const;
  // Restores what save() wrote.
  void load(torch::serialize::InputArchive& archive, const std::string& prefix);

  // The current α.
  double alpha() const;
  // The policy network.
  TanhGaussianActor& actor() { return actor_; }
  // The sampling generator (a CPU generator on CPU; the global one on other devices).
  c10::optional<at::Generator> generator() const { return generator_; }
  // The settings.
  const SacSettings& settings() const { return settings_; }
  // The device.
  c10::Device device() const { return device_; }

 private:
  SacSettings settings_;
  c10::Device device_;
  double target_entropy_;
  TanhGaussianActor actor_{nullptr};
  TwinCritic critic_{nullptr}, target_critic_{nullptr};
  std::unique_ptr<FusedAdam> actor_opt_, critic_opt_;
  core::DualTemperature alpha_;
  c10::optional<at::Generator> generator_;
};

// Eigen vector -> float32 tensor [1, n] on device.
torch::Tensor to_batch_tensor(const Eigen::VectorXd& v, c10::Device device);
// A [1, n] or [n] tensor -> Eigen vector (copied to the host).
Eigen::VectorXd to_vector(const torch::Tensor& t);
// The host value of a scalar tensor.
double scalar(const torch::Tensor& t);
// scalar(t), or NaN when t is undefined (a metric the configuration does not compute).
double scalar_or_nan(const torch::Tensor& t);

// Plain SAC as an Agent.
class Sac : public Agent {
 public:
  // SAC with parsed settings (parse_sac_settings).
  Sac(const SacSettings& settings, std::int64_t obs_dim, std::int64_t act_dim, c10::Device device,
      std::uint64_t seed);
  std::string name() const override { return "sac"; }
  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step, std::int64_t horizon) override;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override;
  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override;
  std::vector<std::string> metric_names() const override;
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;

 private:
  SacLearner learner_;
};

// Plain SAC of typed settings as a spec, for deep::RunSettings::agent (built in code).
AgentSpec agent_spec(SacSettings settings);

// The sac agent's registry entry (registry.cpp lists it among the built-ins).
AgentEntry sac_entry();

}  // namespace maxinfo::deep
