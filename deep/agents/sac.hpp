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
#include "maxinfo/deep/nets/critic_ensemble.hpp"
#include "maxinfo/deep/nets/fused_adam.hpp"
#include "maxinfo/deep/nets/tanh_gaussian_actor.hpp"
#include "maxinfo/deep/nets/twin_critic.hpp"

namespace maxinfo::deep {

// The critics of a SAC-family learner (docs/theory.md §5.10). The defaults are SAC's twin
// critic (TwinCritic); anything else uses N batched critics (CriticEnsemble): REDQ's random
// subset target and ensemble-mean actor, DroQ's dropout and LayerNorm.
struct CriticSettings {
  std::int64_t critics = 2;        // N
  std::int64_t target_subset = 2;  // M <= N: the target's min runs over M critics drawn per update
  bool actor_mean = false;         // the actor maximises the mean of the N critics, not their min
  double dropout = 0.0;            // drop probability after each hidden Linear, in [0, 1)
  bool layer_norm = false;         // LayerNorm after the dropout
  std::int64_t actor_every = 1;    // critic updates per actor and alpha update, >= 1
  // Whether these are SAC's twin critics (the TwinCritic path).
  bool twin() const {
    return critics == 2 && target_subset == 2 && !actor_mean && dropout == 0.0 && !layer_norm;
  }
};

// OAC's optimistic exploration (Ciosek et al. 2019, docs/theory.md §5.11): the exploring action's
// pre-tanh mean moves along the gradient of Q_UB = mean(Q_1, Q_2) + beta_ub · |Q_1 − Q_2| / 2 by
// √(2δ) in the policy covariance's norm; evaluation is unshifted.
struct OptimismSettings {
  bool on = false;        // off: plain SAC sampling
  double beta_ub = 4.66;  // β_UB >= 0
  double delta = 23.53;   // δ > 0
};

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
  CriticSettings critic{};                     // SAC's twin critic unless an agent says otherwise
  OptimismSettings optimism{};                 // off unless an agent says otherwise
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
  // The critic and actor losses, the batch mean of Q_1 and the entropy estimate −mean log π (the
  // last actor step's when this update took none).
  torch::Tensor critic_loss, actor_loss, q_mean, entropy;
  // The α this step used (its value before the step's own α update).
  double alpha = 0.0;
  // Whether this update stepped the actor and α (every CriticSettings::actor_every updates).
  bool actor_updated = true;
};

// The SAC learner: actor, twin critic with its Polyak target, their optimisers and α.
class SacLearner {
 public:
  // Builds the networks on device, initialised from seed (torch's generator is seeded here).
  SacLearner(std::int64_t obs_dim, std::int64_t act_dim, SacSettings settings, c10::Device device,
             std::uint64_t seed);

  // One critic step and Polyak target update, then (every critic.actor_every updates) an actor
  // step and an α step, on batch, with bonus (may be null) added to the soft value.
  SacStepStats update(const TransitionBatch& batch, ExplorationBonus* bonus);
  // The critic target y = r (+ b(s, a, s')) + γ (1 − d) [min Q̄(s', a') − α log π(a'|s') +
  // b̄(s', a')], a' ~ π, [B], no gradient; update() computes it first (it draws a' and REDQ's
  // subset from the learner's generator).
  torch::Tensor soft_target(const TransitionBatch& batch, ExplorationBonus* bonus);
  // a ~ π(·|obs) for obs [B, obs_dim], no gradient, drawn from this learner's generator; with
  // optimism on, from OAC's shifted Gaussian.
  torch::Tensor sample_action(const torch::Tensor& obs);
  // Q_UB(s, tanh(pre_tanh_mean)) = mean(Q_1, Q_2) + β_UB |Q_1 − Q_2| / 2 of the online twin
  // critic, [B], differentiable in pre_tanh_mean (OAC's upper bound).
  torch::Tensor q_upper_bound(const torch::Tensor& obs, const torch::Tensor& pre_tanh_mean);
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
  // The N batched critics and their targets (null when the critics are the twin).
  CriticEnsemble& critics() { return critics_; }
  CriticEnsemble& target_critics() { return target_critics_; }

 private:
  // min over the target critics at (s', a') (all of TwinCritic's, or a random subset), [B].
  torch::Tensor target_min_q(const torch::Tensor& next_obs, const torch::Tensor& next_action);
  // The value the actor maximises at (s, a): min of the twin, or mean or min of the N critics.
  torch::Tensor actor_q(const torch::Tensor& obs, const torch::Tensor& action);
  // OAC's exploring action at obs.
  torch::Tensor optimistic_action(const torch::Tensor& obs);
  // The critic module in use and its target (for checkpoints).
  const torch::nn::Module& critic_module() const;
  torch::nn::Module& critic_module();
  const torch::nn::Module& target_module() const;
  torch::nn::Module& target_module();

  SacSettings settings_;
  c10::Device device_;
  double target_entropy_;
  TanhGaussianActor actor_{nullptr};
  TwinCritic critic_{nullptr}, target_critic_{nullptr};        // settings_.critic.twin()
  CriticEnsemble critics_{nullptr}, target_critics_{nullptr};  // otherwise
  std::unique_ptr<FusedAdam> actor_opt_, critic_opt_;
  core::DualTemperature alpha_;
  c10::optional<at::Generator> generator_;
  std::int64_t updates_ = 0;                      // critic updates (for actor_every)
  torch::Tensor last_actor_loss_, last_entropy_;  // the last actor step's
};

// OAC's exploring mean μ_E = μ + √(2δ) Σ g / (√(gᵀ Σ g) + 1e-5), Σ = diag(exp(2 log_std)), per
// row of mean, log_std and g (the gradient of Q_UB in μ), [B, A] each.
torch::Tensor optimistic_mean(const torch::Tensor& mean, const torch::Tensor& log_std,
                              const torch::Tensor& gradient, double delta);

// Eigen vector -> float32 tensor [1, n] on device.
torch::Tensor to_batch_tensor(const Eigen::VectorXd& v, c10::Device device);
// A [1, n] or [n] tensor -> Eigen vector (copied to the host).
Eigen::VectorXd to_vector(const torch::Tensor& t);
// The host value of a scalar tensor.
double scalar(const torch::Tensor& t);

// A SacLearner alone as an Agent: sac, and the learners that differ from it only in their
// settings (redq, droq, oac).
class Sac : public Agent {
 public:
  // The learner with parsed settings (parse_sac_settings), under the registry name name.
  Sac(const SacSettings& settings, std::int64_t obs_dim, std::int64_t act_dim, c10::Device device,
      std::uint64_t seed, std::string name = "sac");
  std::string name() const override { return name_; }
  Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step, std::int64_t horizon) override;
  Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) override;
  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override;
  std::vector<std::string> metric_names() const override;
  void save(torch::serialize::OutputArchive& archive) const override;
  void load(torch::serialize::InputArchive& archive) override;

 private:
  SacLearner learner_;
  std::string name_;
};

// A Sac of typed settings as a spec named name, for deep::RunSettings::agent (built in code) and
// the entries of sac's variants.
AgentSpec agent_spec(SacSettings settings, std::string name = "sac");

// The sac agent's registry entry (registry.cpp lists it among the built-ins).
AgentEntry sac_entry();

}  // namespace maxinfo::deep
