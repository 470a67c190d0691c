// MaxInfoSAC (Sukhija et al. 2025, docs/theory.md §5): SAC whose soft value carries β times the
// standardised bonus u (by default the dynamics ensemble's information gain), in the critic
// target at (s', a' ~ π) and in the actor loss at (s, a ~ π) with the gradient flowing through
// the bonus's model into a. β is tuned against a Polyak target actor; α exactly as in SAC. Per
// update, in the official JAX order: critic, target critic, actor (with the 2B bonus pass), α, β
// and the target actor, then one step of the bonus's model on the same batch.

#include <torch/torch.h>

#include "maxinfo/deep/agents/maxinfosac.hpp"

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/bonus_sac_agent.hpp"

namespace maxinfo::deep {
namespace {

constexpr char kName[] = "maxinfosac";

// β's dual descent, or none (β stays at beta_initial).
std::optional<core::DualTemperatureOptions> beta_tuning(const MaxInfoSacOptions& o) {
  if (!o.tune_beta) return std::nullopt;
  core::DualTemperatureOptions t;
  t.initial = o.beta_initial;
  t.learning_rate = o.beta_learning_rate;
  return t;
}

class MaxInfoSac : public BonusSacAgent {
 public:
  MaxInfoSac(const MaxInfoSacOptions& o, std::int64_t obs_dim, std::int64_t act_dim,
             c10::Device device, std::uint64_t seed, int threads, std::string name)
      : BonusSacAgent(o.sac, o.bonus, obs_dim, act_dim, device, seed, beta_tuning(o),
                      o.beta_initial, threads),
        tuned_(o.tune_beta),
        name_(std::move(name)) {}

  std::string name() const override { return name_; }

  std::vector<double> update(const TransitionBatch& batch, bool want_metrics) override {
    const double beta = bonus_.beta();
    torch::Tensor model_loss;
    const SacStepStats s = update_learner_and_bonus(batch, model_loss);
    if (!want_metrics) return {};
    std::vector<double> m = {
        scalar(s.critic_loss), scalar(s.actor_loss),       s.alpha, beta, scalar(s.entropy),
        scalar(s.q_mean),      scalar(bonus_.last_value())};
    if (tuned_) m.push_back(scalar(bonus_.last_target_value()));
    m.push_back(scalar(model_loss));
    return m;
  }

  // With the information gain: info_gain, target_info_gain (tuned β only), ensemble_mse; each
  // bonus names its own.
  std::vector<std::string> metric_names() const override {
    const BonusInfo& b = bonus_.info();
    std::vector<std::string> names = {"critic_loss", "actor_loss", "alpha",       "beta",
                                      "entropy",     "q_mean",     b.value_column};
    if (tuned_) names.push_back("target_" + b.value_column);
    names.push_back(b.loss_column);
    return names;
  }

 private:
  bool tuned_;
  std::string name_;
};

}  // namespace

const core::OptionSchema<MaxInfoSacOptions>& maxinfosac_options() {
  static const core::OptionSchema<MaxInfoSacOptions> schema = [] {
    core::OptionSchema<MaxInfoSacOptions> s;
    s.include(sac_options(), &MaxInfoSacOptions::sac)
        .positive("beta.initial", &MaxInfoSacOptions::beta_initial, "1.0",
                  "maxinfosac's information weight beta at the start")
        .flag("beta.tune", &MaxInfoSacOptions::tune_beta, "true",
              "tune beta by dual descent against a target actor; false keeps beta.initial")
        .option({.key = "beta.learning_rate",
                 .accepts = "a number > 0",
                 .default_yaml = "0.0003",
                 .doc = "Adam step size of log beta (read only with beta.tune)"},
                [](const core::OptionsReader& r, const std::string& k, MaxInfoSacOptions& o) {
                  if (o.tune_beta) o.beta_learning_rate = r.positive(k);
                });
    return s;
  }();
  return schema;
}

MaxInfoSacOptions parse_maxinfosac_options(const YAML::Node& agent) {
  MaxInfoSacOptions o = maxinfosac_options().parse(agent, "agent");
  o.bonus = parse_bonus(agent);
  if (o.tune_beta && o.bonus.info.transition)
    throw UsageError("config key 'agent.bonus': '" + o.bonus.info.name +
                     "' is defined on stored transitions only, so " +
                     agent["name"].as<std::string>(kName) +
                     " cannot tune beta "
                     "against a target policy; set agent.beta.tune=false, or use sac-intrinsic or "
                     "eps-maxinfosac");
  return o;
}

AgentSpec agent_spec(MaxInfoSacOptions options, std::string name) {
  return {name,
          [o = std::move(options), name](std::int64_t obs_dim, std::int64_t act_dim,
                                         c10::Device device, std::uint64_t seed, int threads) {
            return std::make_unique<MaxInfoSac>(o, obs_dim, act_dim, device, seed, threads, name);
          }};
}

AgentEntry maxinfosac_entry() {
  return {.info = {.name = kName,
                   .description = "SAC + beta * a standardised bonus (the ensemble's information "
                                  "gain) in critic target and actor loss, beta auto-tuned"},
          .takes_bonus = true,
          .options = maxinfosac_options().docs(),
          .parse = [](const YAML::Node& agent) {
            return agent_spec(parse_maxinfosac_options(agent)).make;
          }};
}

}  // namespace maxinfo::deep
