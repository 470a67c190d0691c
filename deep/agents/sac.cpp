#include "maxinfo/deep/agents/sac.hpp"

#include <torch/torch.h>

#include <cmath>
#include <limits>
#include <sstream>
#include <tuple>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/archive.hpp"

namespace maxinfo::deep {

const core::OptionSchema<SacSettings>& sac_options() {
  static const core::OptionSchema<SacSettings> schema = [] {
    core::OptionSchema<SacSettings> s;
    s.positive_integers("hidden", &SacSettings::hidden, "[256, 256]",
                        "actor and critic hidden widths (ReLU, orthogonal init as jaxrl)",
                        "a list of positive layer widths, e.g. [256, 256]")
        .positive("learning_rate", &SacSettings::learning_rate, "0.0003",
                  "Adam step size of the actor, the critics and alpha")
        .number("gamma", &SacSettings::gamma, "0.99", "discount", "0 <= gamma < 1",
                [](double g) { return g >= 0 && g < 1; })
        .number("tau", &SacSettings::tau, "0.005",
                "Polyak rate of the target critic (and of maxinfosac's target actor)",
                "0 < tau <= 1", [](double t) { return t > 0 && t <= 1; })
        .positive("alpha.initial", &SacSettings::initial_alpha, "1.0",
                  "entropy temperature alpha at the start")
        .flag("alpha.tune", &SacSettings::tune_alpha, "true",
              "tune alpha by dual descent to target_entropy; false keeps alpha.initial")
        .option({.key = "target_entropy",
                 .accepts = "'auto' or a finite number",
                 .default_yaml = "auto",
                 .doc = "the entropy alpha is tuned to; auto = -|A|"},
                [](const core::OptionsReader& r, const std::string& k, SacSettings& o) {
                  o.target_entropy_auto = r.is(k, "auto");
                  if (!o.target_entropy_auto)
                    o.target_entropy = r.number(
                        k, [](double) { return true; }, "'auto' or a finite number");
                });
    return s;
  }();
  return schema;
}

SacSettings parse_sac_settings(const YAML::Node& agent) {
  return sac_options().parse(agent, "agent");
}

namespace {
constexpr char kName[] = "sac";
}  // namespace

AgentSpec agent_spec(SacSettings settings, std::string name) {
  return {name, [s = std::move(settings), name](std::int64_t obs_dim, std::int64_t act_dim,
                                                c10::Device device, std::uint64_t seed, int) {
            return std::make_unique<Sac>(s, obs_dim, act_dim, device, seed, name);
          }};
}

AgentEntry sac_entry() {
  return {
      .info = {.name = "sac",
               .description =
                   "soft actor-critic: twin critics, tanh-Gaussian actor, auto-tuned alpha",
               .steps_per_second = 90.0},
      .options = sac_options().docs(),
      .parse = [](const YAML::Node& agent) { return agent_spec(parse_sac_settings(agent)).make; }};
}

SacLearner::SacLearner(std::int64_t obs_dim, std::int64_t act_dim, SacSettings settings,
                       c10::Device device, std::uint64_t seed)
    : settings_(std::move(settings)),
      device_(device),
      target_entropy_(settings_.target_entropy_auto ? -static_cast<double>(act_dim)
                                                    : settings_.target_entropy),
      alpha_([&] {
        core::DualTemperatureOptions o;
        o.initial = settings_.initial_alpha;
        o.learning_rate = settings_.learning_rate;
        return o;
      }()) {
  // Initial weights come from torch's global generator: seed it so the networks depend only on
  // the run's seed (the sampling generator below is separate, so later draws do not race it).
  torch::manual_seed(seed);
  actor_ = TanhGaussianActor(ActorOptions{obs_dim, act_dim, settings_.hidden}, device);
  const CriticSettings& c = settings_.critic;
  if (c.critics < 1 || c.target_subset < 1 || c.target_subset > c.critics || c.actor_every < 1)
    fail("SacLearner: critic settings need 1 <= target_subset <= critics and actor_every >= 1");
  if (settings_.optimism.on && !c.twin()) fail("SacLearner: OAC's optimism needs twin critics");
  if (c.twin()) {
    critic_ = TwinCritic(CriticOptions{obs_dim, act_dim, settings_.hidden}, device);
    target_critic_ = make_target(critic_);
  } else {
    critics_ = CriticEnsemble(CriticEnsembleOptions{.obs_dim = obs_dim,
                                                    .act_dim = act_dim,
                                                    .critics = c.critics,
                                                    .hidden = settings_.hidden,
                                                    .dropout = c.dropout,
                                                    .layer_norm = c.layer_norm},
                              device);
    target_critics_ = make_target(critics_);
  }
  AdamSettings adam;
  adam.learning_rate = settings_.learning_rate;
  actor_opt_ = std::make_unique<FusedAdam>(actor_->parameters(), adam);
  critic_opt_ = std::make_unique<FusedAdam>(critic_module().parameters(), adam);
  if (device.is_cpu()) {
    generator_ = at::make_generator<at::CPUGeneratorImpl>(core::splitmix64(seed ^ 0x5ac));
  }
}

double SacLearner::alpha() const {
  return settings_.tune_alpha ? alpha_.value() : settings_.initial_alpha;
}

SacStepStats SacLearner::update(const TransitionBatch& batch, ExplorationBonus* bonus) {
  SacStepStats stats;
  const double alpha_now = alpha();
  stats.alpha = alpha_now;

  // Critic: the soft target under the current policy, no gradient anywhere in it; then one Adam
  // step on Σ_i mean (Q_i − y)², one backward pass for all heads. (Computing the target on a
  // second thread beside the critic's forward pass was measured no faster: docs/performance.md.)
  const torch::Tensor target = soft_target(batch, bonus);
  critic_opt_->zero_grad();
  torch::Tensor critic_loss, q_first;
  if (critic_) {
    const auto [q1, q2] = critic_->forward(batch.obs, batch.action);
    const torch::Tensor loss1 = (q1 - target).square().mean();
    const torch::Tensor loss2 = (q2 - target).square().mean();
    (loss1 + loss2).backward();
    critic_loss = loss1.detach() + loss2.detach();
    q_first = q1.detach();
  } else if (critics_->options().dropout == 0.0) {
    // REDQ: the same sum, critic by critic while each one's activations are in cache (equal bit
    // for bit to the batched graph below; N = 10 critics' activations overflow L2 otherwise).
    critic_loss = critics_->backward_squared_error(batch.obs, batch.action, target, &q_first).sum();
  } else {
    // Σ_i mean_b (Q_i − y)², as the twin's loss1 + loss2; DroQ's dropout masks span the N.
    const torch::Tensor q = critics_->forward(batch.obs, batch.action, generator_);
    const torch::Tensor loss = (q - target.unsqueeze(0)).square().mean(1).sum();
    loss.backward();
    critic_loss = loss.detach();
    q_first = q[0].detach();
  }
  critic_opt_->step();
  polyak_update(target_module(), critic_module(), settings_.tau);
  stats.critic_loss = critic_loss;
  stats.q_mean = q_first.mean();

  // The actor and α every actor_every critic updates (REDQ's policy delay), on the new critics.
  stats.actor_updated = ++updates_ % settings_.critic.actor_every == 0;
  if (!stats.actor_updated) {
    stats.actor_loss = last_actor_loss_;
    stats.entropy = last_entropy_;
    return stats;
  }

  // Actor: gradients only for the actor's weights (the critic and any bonus network are read,
  // not trained, so their weight gradients would be wasted work).
  const ActorSample pi = actor_->sample(batch.obs, generator_);
  torch::Tensor value = actor_q(batch.obs, pi.action);
  if (bonus != nullptr) {
    const torch::Tensor extra = bonus->actor_bonus(batch.obs, pi.action);
    if (extra.defined()) value = value + extra;
  }
  const torch::Tensor actor_loss = (alpha_now * pi.log_prob - value).mean();
  std::vector<torch::Tensor> params = actor_->parameters();
  std::vector<torch::Tensor> grads = torch::autograd::grad({actor_loss}, params);
  for (std::size_t i = 0; i < params.size(); ++i) params[i].mutable_grad() = grads[i];
  actor_opt_->step();

  // α: descend log α · (H − H̄), H estimated by −mean log π on this batch.
  const torch::Tensor entropy = -pi.log_prob.detach().mean();
  if (settings_.tune_alpha) alpha_.update(entropy.item<double>(), target_entropy_);

  stats.actor_loss = last_actor_loss_ = actor_loss.detach();
  stats.entropy = last_entropy_ = entropy;
  return stats;
}

torch::Tensor SacLearner::soft_target(const TransitionBatch& batch, ExplorationBonus* bonus) {
  torch::NoGradGuard no_grad;
  const double alpha_now = alpha();
  const ActorSample next = actor_->sample(batch.next_obs, generator_);
  torch::Tensor soft_extra = -alpha_now * next.log_prob;  // −α log π(a'|s') + b̄(s', a')
  torch::Tensor reward = batch.reward;                    // r, or r + b(s, a, s')
  if (bonus != nullptr) {
    const torch::Tensor extra = bonus->target_bonus(batch.next_obs, next.action);
    if (extra.defined()) soft_extra = soft_extra + extra;
    const torch::Tensor on_reward = bonus->reward_bonus(batch);
    if (on_reward.defined()) reward = reward + on_reward;
  }
  return reward + settings_.gamma * (1.0 - batch.terminated) *
                      (target_min_q(batch.next_obs, next.action) + soft_extra);
}

torch::Tensor SacLearner::target_min_q(const torch::Tensor& next_obs,
                                       const torch::Tensor& next_action) {
  if (target_critic_) {
    const auto [tq1, tq2] = target_critic_->forward(next_obs, next_action);
    return torch::min(tq1, tq2);
  }
  // REDQ: M of the N target critics, drawn without replacement per update, shared by the batch.
  const CriticSettings& c = settings_.critic;
  if (c.target_subset < c.critics && target_critics_->options().dropout == 0.0) {
    // only the M drawn critics are evaluated; the same values as all N then a selection
    const torch::Tensor subset =
        torch::randperm(c.critics, generator_, torch::TensorOptions().dtype(torch::kLong))
            .slice(0, 0, c.target_subset)
            .to(next_obs.device());
    return std::get<0>(target_critics_->forward_members(next_obs, next_action, subset).min(0));
  }
  torch::Tensor q = target_critics_->forward(next_obs, next_action, generator_);
  if (c.target_subset < c.critics) {
    const torch::Tensor subset =
        torch::randperm(c.critics, generator_, torch::TensorOptions().dtype(torch::kLong))
            .slice(0, 0, c.target_subset)
            .to(q.device());
    q = q.index_select(0, subset);
  }
  return std::get<0>(q.min(0));
}

torch::Tensor SacLearner::actor_q(const torch::Tensor& obs, const torch::Tensor& action) {
  if (critic_) return critic_->min_q(obs, action);
  const torch::Tensor q = critics_->forward(obs, action, generator_);
  return settings_.critic.actor_mean ? q.mean(0) : std::get<0>(q.min(0));
}

const torch::nn::Module& SacLearner::critic_module() const {
  if (critic_) return *critic_;
  return *critics_;
}

torch::nn::Module& SacLearner::critic_module() {
  if (critic_) return *critic_;
  return *critics_;
}

const torch::nn::Module& SacLearner::target_module() const {
  if (target_critic_) return *target_critic_;
  return *target_critics_;
}

torch::nn::Module& SacLearner::target_module() {
  if (target_critic_) return *target_critic_;
  return *target_critics_;
}

torch::Tensor SacLearner::q_upper_bound(const torch::Tensor& obs,
                                        const torch::Tensor& pre_tanh_mean) {
  if (!critic_) fail("SacLearner::q_upper_bound needs twin critics");
  const auto [q1, q2] = critic_->forward(obs, torch::tanh(pre_tanh_mean));
  return 0.5 * (q1 + q2) + settings_.optimism.beta_ub * 0.5 * (q1 - q2).abs();
}

torch::Tensor optimistic_mean(const torch::Tensor& mean, const torch::Tensor& log_std,
                              const torch::Tensor& gradient, double delta) {
  const torch::Tensor variance = torch::exp(2.0 * log_std);
  const torch::Tensor step = variance * gradient;  // Σ g
  const torch::Tensor norm = (gradient * step).sum(-1, /*keepdim=*/true).sqrt();
  return mean + std::sqrt(2.0 * delta) * step / (norm + 1e-5);
}

torch::Tensor SacLearner::optimistic_action(const torch::Tensor& obs) {
  torch::Tensor mean, log_std;
  {
    torch::NoGradGuard no_grad;
    std::tie(mean, log_std) = actor_->forward(obs);
  }
  torch::Tensor g;
  {
    torch::AutoGradMode grad_on(true);  // the caller may have gradients off
    const torch::Tensor mu = mean.detach().requires_grad_(true);
    g = torch::autograd::grad({q_upper_bound(obs, mu).sum()}, {mu})[0];
  }
  torch::NoGradGuard no_grad;
  const torch::Tensor shifted = optimistic_mean(mean, log_std, g, settings_.optimism.delta);
  const torch::Tensor eps = torch::randn(mean.sizes(), generator_, mean.options());
  return torch::tanh(shifted + torch::exp(log_std) * eps);
}

torch::Tensor SacLearner::sample_action(const torch::Tensor& obs) {
  if (settings_.optimism.on) return optimistic_action(obs);
  torch::NoGradGuard no_grad;
  return actor_->sample(obs, generator_).action;
}

torch::Tensor SacLearner::deterministic_action(const torch::Tensor& obs) {
  torch::NoGradGuard no_grad;
  return actor_->deterministic_action(obs);
}

void SacLearner::save(torch::serialize::OutputArchive& archive, const std::string& prefix) const {
  write_trainable(archive, prefix + "/actor", *actor_, *actor_opt_);
  write_trainable(archive, prefix + "/critic", critic_module(), *critic_opt_);
  torch::serialize::OutputArchive t;
  target_module().save(t);
  archive.write(prefix + "/target_critic", t);
  write_temperature(archive, prefix + "/alpha", alpha_);
  if (generator_) write_generator(archive, prefix + "/generator", *generator_);
  // Only a delayed actor needs the count and its last losses (SAC's checkpoints stay as they were).
  if (settings_.critic.actor_every > 1) {
    write_int(archive, prefix + "/updates", updates_);
    if (last_actor_loss_.defined()) {
      archive.write(prefix + "/last_actor_loss", last_actor_loss_, /*is_buffer=*/true);
      archive.write(prefix + "/last_entropy", last_entropy_, /*is_buffer=*/true);
    }
  }
}

void SacLearner::load(torch::serialize::InputArchive& archive, const std::string& prefix) {
  read_trainable(archive, prefix + "/actor", *actor_, *actor_opt_);
  read_trainable(archive, prefix + "/critic", critic_module(), *critic_opt_);
  torch::serialize::InputArchive t;
  archive.read(prefix + "/target_critic", t);
  target_module().load(t);
  read_temperature(archive, prefix + "/alpha", alpha_);
  if (generator_) read_generator(archive, prefix + "/generator", *generator_);
  if (settings_.critic.actor_every > 1) {
    updates_ = read_int(archive, prefix + "/updates");
    torch::Tensor loss, entropy;
    if (archive.try_read(prefix + "/last_actor_loss", loss, /*is_buffer=*/true) &&
        archive.try_read(prefix + "/last_entropy", entropy, /*is_buffer=*/true)) {
      last_actor_loss_ = loss;
      last_entropy_ = entropy;
    }
  }
}

torch::Tensor to_batch_tensor(const Eigen::VectorXd& v, c10::Device device) {
  torch::Tensor t = torch::empty({1, static_cast<std::int64_t>(v.size())}, torch::kFloat32);
  float* p = t.data_ptr<float>();
  for (Eigen::Index i = 0; i < v.size(); ++i) p[i] = static_cast<float>(v[i]);
  return device.is_cpu() ? t : t.to(device);
}

Eigen::VectorXd to_vector(const torch::Tensor& t) {
  const torch::Tensor c = t.detach().to(torch::kCPU, torch::kFloat64).contiguous().reshape({-1});
  return Eigen::Map<const Eigen::VectorXd>(c.data_ptr<double>(), c.numel());
}

double scalar(const torch::Tensor& t) {
  return t.item<double>();
}

Sac::Sac(const SacSettings& settings, std::int64_t obs_dim, std::int64_t act_dim,
         c10::Device device, std::uint64_t seed, std::string name)
    : learner_(obs_dim, act_dim, settings, device, seed), name_(std::move(name)) {}

Eigen::VectorXd Sac::act(const Eigen::VectorXd& obs, std::int64_t, std::int64_t) {
  return to_vector(learner_.sample_action(to_batch_tensor(obs, learner_.device())));
}

Eigen::VectorXd Sac::evaluate(const Eigen::VectorXd& obs) {
  return to_vector(learner_.deterministic_action(to_batch_tensor(obs, learner_.device())));
}

std::vector<double> Sac::update(const TransitionBatch& batch, bool want_metrics) {
  const SacStepStats s = learner_.update(batch, nullptr);
  if (!want_metrics) return {};
  return {scalar(s.critic_loss), scalar(s.actor_loss), s.alpha, scalar(s.entropy),
          scalar(s.q_mean)};
}

std::vector<std::string> Sac::metric_names() const {
  return {"critic_loss", "actor_loss", "alpha", "entropy", "q_mean"};
}

void Sac::save(torch::serialize::OutputArchive& archive) const {
  learner_.save(archive, "sac");
}

void Sac::load(torch::serialize::InputArchive& archive) {
  learner_.load(archive, "sac");
}

}  // namespace maxinfo::deep
