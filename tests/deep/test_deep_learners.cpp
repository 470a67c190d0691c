// REDQ's, DroQ's and OAC's changes to SAC's learner against hand computations and closed forms
// (docs/theory.md §5.10, §5.11), and the six new agents through the registry.
#include <ATen/CPUGeneratorImpl.h>
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/agents/sac_variants.hpp"

namespace maxinfo::deep {
namespace {

TransitionBatch batch_of(std::int64_t b, std::int64_t obs, std::int64_t act, std::uint64_t seed) {
  torch::manual_seed(seed);
  return {torch::randn({b, obs}), torch::rand({b, act}) * 2 - 1, torch::randn({b}),
          torch::randn({b, obs}), (torch::rand({b}) < 0.2).to(torch::kFloat)};
}

SacSettings redq_settings(std::int64_t n, std::int64_t m, std::int64_t actor_every) {
  SacSettings s;
  s.hidden = {16, 16};
  s.critic = {.critics = n, .target_subset = m, .actor_mean = true, .actor_every = actor_every};
  return s;
}

// y = r + γ(1 − d)(min over the M target critics the generator picks − α log π(a'|s')), the
// subset drawn after a' from the same generator, replayed here from a copy of its state.
TEST(Redq, TheTargetIsTheMinOverTheSeededSubsetOfTargetCritics) {
  at::set_num_threads(1);
  const TransitionBatch batch = batch_of(8, 3, 2, 1);
  for (const auto& [n, m] : {std::pair{10, 2}, std::pair{5, 3}, std::pair{4, 4}}) {
    SacLearner learner(3, 2, redq_settings(n, m, 1), c10::Device(c10::kCPU), 5);
    for (int i = 0; i < 3; ++i) learner.update(batch, nullptr);  // targets apart from the critics
    at::Generator g = learner.generator()->clone();
    const torch::Tensor y = learner.soft_target(batch, nullptr);
    torch::NoGradGuard no_grad;
    const ActorSample next = learner.actor()->sample(batch.next_obs, g);
    const torch::Tensor q = learner.target_critics()->forward(batch.next_obs, next.action);
    const torch::Tensor subset = torch::randperm(n, g, torch::TensorOptions().dtype(torch::kLong));
    const double gamma = learner.settings().gamma, alpha = learner.alpha();
    for (std::int64_t b = 0; b < 8; ++b) {
      double lowest = INFINITY;
      for (std::int64_t j = 0; j < (m < n ? m : n); ++j)
        lowest = std::min(lowest, q[subset[j].item<std::int64_t>()][b].item<double>());
      const double expected =
          batch.reward[b].item<double>() + gamma * (1.0 - batch.terminated[b].item<double>()) *
                                               (lowest - alpha * next.log_prob[b].item<double>());
      EXPECT_NEAR(y[b].item<double>(), expected, 1e-5) << n << " of " << m << " row " << b;
    }
  }
}

// The actor maximises the mean of the N (updated) critics, and steps once per actor_every
// updates: its weights stay put in between, and the reported loss is the last step's.
TEST(Redq, TheActorFollowsTheCriticsMeanOncePerActorEvery) {
  at::set_num_threads(1);
  const TransitionBatch batch = batch_of(16, 3, 1, 2);
  SacLearner learner(3, 1, redq_settings(6, 2, 3), c10::Device(c10::kCPU), 6);
  auto weights = [&] { return learner.actor()->parameters()[0].clone(); };
  for (int i = 1; i <= 6; ++i) {
    const torch::Tensor before = weights();
    TanhGaussianActor copy = make_target(learner.actor());
    at::Generator g = learner.generator()->clone();
    const SacStepStats s = learner.update(batch, nullptr);
    EXPECT_EQ(s.actor_updated, i % 3 == 0) << i;
    EXPECT_EQ(torch::equal(before, weights()), i % 3 != 0) << i;
    if (!s.actor_updated) continue;
    // Replay the draws: a' and the subset of the target, then π's sample.
    torch::NoGradGuard no_grad;
    copy->sample(batch.next_obs, g);
    torch::randperm(6, g, torch::TensorOptions().dtype(torch::kLong));
    const ActorSample pi = copy->sample(batch.obs, g);
    const torch::Tensor q = learner.critics()->forward(batch.obs, pi.action);
    const double expected = (s.alpha * pi.log_prob - q.mean(0)).mean().item<double>();
    const double with_min = (s.alpha * pi.log_prob - std::get<0>(q.min(0))).mean().item<double>();
    EXPECT_NEAR(s.actor_loss.item<double>(), expected, 1e-5);
    EXPECT_GT(std::abs(expected - with_min), 1e-3);  // the wrong variant is distinguishable
  }
}

// DroQ's entry builds two critics with dropout 0.01 and LayerNorm (their effects are the
// CriticEnsemble tests'), and its target draws dropout masks: two evaluations from different
// generator states differ even with the same a'.
TEST(Droq, ItsCriticsUseDropoutAndLayerNormInTheTargetToo) {
  at::set_num_threads(1);
  YAML::Node block = agent_defaults();
  const CriticSettings c = parse_droq_critics(block);
  EXPECT_EQ(c.critics, 2);
  EXPECT_EQ(c.dropout, 0.01);
  EXPECT_TRUE(c.layer_norm);
  EXPECT_TRUE(c.actor_mean);
  SacSettings s;
  s.hidden = {16, 16};
  s.critic = c;
  s.critic.dropout = 0.3;
  SacLearner learner(3, 1, s, c10::Device(c10::kCPU), 7);
  const TransitionBatch batch = batch_of(8, 3, 1, 3);
  at::Generator g1 = at::make_generator<at::CPUGeneratorImpl>(1);
  at::Generator g2 = at::make_generator<at::CPUGeneratorImpl>(2);
  const torch::Tensor a = batch.action;
  const torch::Tensor t1 = learner.target_critics()->forward(batch.next_obs, a, g1);
  const torch::Tensor t2 = learner.target_critics()->forward(batch.next_obs, a, g2);
  EXPECT_GT((t1 - t2).abs().max().item<double>(), 1e-4);
}

// OAC's exploring mean on a quadratic upper bound Q_UB(μ) = −½|μ − c|²: g = c − μ, so
// μ_E = μ + √(2δ) Σ(c − μ) / √((c − μ)ᵀ Σ (c − μ)), and the shift's Σ⁻¹-norm is √(2δ).
TEST(Oac, TheShiftMatchesTheClosedFormOnAQuadraticBound) {
  const torch::Tensor mu = torch::tensor({{0.2, -0.5, 1.0}}, torch::kFloat64);
  const torch::Tensor log_std = torch::tensor({{-1.0, 0.0, 0.5}}, torch::kFloat64);
  const torch::Tensor c = torch::tensor({{1.0, 0.5, -1.0}}, torch::kFloat64);
  const torch::Tensor m = mu.clone().requires_grad_(true);
  const torch::Tensor g = torch::autograd::grad({(-0.5 * (m - c).square().sum())}, {m})[0];
  const double delta = 23.53;
  const torch::Tensor shifted = optimistic_mean(mu, log_std, g, delta);
  const torch::Tensor sigma2 = torch::exp(2 * log_std);
  const torch::Tensor d = c - mu;
  const double norm = std::sqrt((d * sigma2 * d).sum().item<double>());
  const torch::Tensor expected = mu + std::sqrt(2 * delta) * sigma2 * d / (norm + 1e-5);
  EXPECT_TRUE(torch::allclose(shifted, expected, 1e-12, 1e-12));
  const torch::Tensor step = shifted - mu;
  EXPECT_NEAR((step * step / sigma2).sum().item<double>(), 2 * delta, 1e-3);
}

// The gradient OAC shifts along is ∇_μ Q_UB of the learner's own twin critic, against central
// finite differences; evaluation stays tanh(mean), and exploring actions move toward Q_UB.
TEST(Oac, TheUpperBoundsGradientMatchesFiniteDifferencesAndEvaluationIsUnshifted) {
  at::set_num_threads(1);
  SacSettings s;
  s.hidden = {16, 16};
  s.optimism = kOacOptimism;
  SacLearner learner(3, 2, s, c10::Device(c10::kCPU), 8);
  const TransitionBatch batch = batch_of(32, 3, 2, 4);
  for (int i = 0; i < 20; ++i) learner.update(batch, nullptr);
  const torch::Tensor obs = torch::randn({1, 3}).to(torch::kFloat);
  const torch::Tensor mu = torch::tensor({{0.3f, -0.2f}}).requires_grad_(true);
  const torch::Tensor g = torch::autograd::grad({learner.q_upper_bound(obs, mu).sum()}, {mu})[0];
  torch::NoGradGuard no_grad;
  const double h = 1e-3;  // small enough not to cross a ReLU kink here
  for (int j = 0; j < 2; ++j) {
    torch::Tensor up = mu.detach().clone(), down = mu.detach().clone();
    up[0][j] += h;
    down[0][j] -= h;
    const double fd =
        (learner.q_upper_bound(obs, up) - learner.q_upper_bound(obs, down)).item<double>() /
        (2 * h);
    EXPECT_NEAR(g[0][j].item<double>(), fd, 1e-2 * (1 + std::abs(fd))) << j;
  }
  EXPECT_TRUE(torch::equal(learner.deterministic_action(obs),
                           torch::tanh(learner.actor()->forward(obs).first)));
  // The mean exploring action has a higher upper bound than the mean policy action.
  torch::Tensor sum = torch::zeros({1, 2});
  for (int i = 0; i < 400; ++i) sum += learner.sample_action(obs);
  const torch::Tensor mean_action = (sum / 400).clamp(-0.999, 0.999);
  const torch::Tensor policy_mean = learner.actor()->forward(obs).first;
  EXPECT_GT(learner.q_upper_bound(obs, torch::atanh(mean_action)).item<double>(),
            learner.q_upper_bound(obs, policy_mean).item<double>());
}

// The six agents are registered with their update-to-data ratios; a bonus is refused on those
// without one.
TEST(NewAgents, AreRegisteredWithTheirUpdateRatios) {
  const std::vector<std::pair<std::string, std::int64_t>> expected = {
      {"redq", 20},        {"maxinforedq", 20}, {"droq", 20},
      {"maxinfodroq", 20}, {"oac", 1},          {"maxinfooac", 1}};
  for (const auto& [name, utd] : expected) {
    const AgentEntry* e = find_agent(name);
    ASSERT_NE(e, nullptr) << name;
    EXPECT_EQ(e->info.updates_per_step, utd) << name;
    EXPECT_EQ(e->takes_bonus, name.rfind("maxinfo", 0) == 0) << name;
    YAML::Node block = agent_defaults();
    block["name"] = name;
    EXPECT_EQ(parse_agent(block).updates_per_step, utd);
    block["updates_per_step"] = 3;
    EXPECT_EQ(parse_agent(block).updates_per_step, 3);
  }
  YAML::Node bad = agent_defaults();
  bad["name"] = "redq";
  bad["redq"]["target_subset"] = 11;
  EXPECT_THROW(parse_agent(bad), UsageError);
}

}  // namespace
}  // namespace maxinfo::deep
