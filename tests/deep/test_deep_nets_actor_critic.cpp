// Tanh-Gaussian log-probabilities, the actor, the twin critic and Polyak targets
// (docs/theory.md §5.2).
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/fused_adam.hpp"
#include "maxinfo/deep/nets/tanh_gaussian_actor.hpp"
#include "maxinfo/deep/nets/twin_critic.hpp"

namespace maxinfo::deep {
namespace {

// One thread and a fixed global seed: results must not depend on scheduling.
class DeepNets : public ::testing::Test {
 protected:
  void SetUp() override {
    at::set_num_threads(1);
    torch::manual_seed(0);
  }
};

// log N(x; mu, sigma) in plain doubles, the reference for the tensor code.
double log_normal(double x, double mu, double sigma) {
  const double z = (x - mu) / sigma;
  return -0.5 * z * z - std::log(sigma) - 0.5 * std::log(2.0 * std::numbers::pi);
}

TEST_F(DeepNets, TanhGaussianDensityIntegratesToOneOverTheOpenInterval) {
  // Midpoint rule on (-1, 1); the density vanishes at the ends faster than any power, so the
  // rule converges even though atanh is unbounded there. Cases include a wide std whose density
  // piles up near the boundary.
  const std::int64_t n = 400000;
  const auto opts = torch::TensorOptions().dtype(torch::kFloat64);
  const torch::Tensor a = (torch::arange(n, opts) + 0.5) * (2.0 / n) - 1.0;
  for (auto [mu, sigma] : {std::pair{0.3, 0.8}, std::pair{-1.0, 0.5}, std::pair{0.0, 1.5}}) {
    const torch::Tensor mean = torch::full({n, 1}, mu, opts);
    const torch::Tensor log_std = torch::full({n, 1}, std::log(sigma), opts);
    const torch::Tensor density =
        torch::exp(tanh_gaussian_log_prob_of_action(mean, log_std, a.unsqueeze(-1)));
    const double integral = density.sum().item<double>() * (2.0 / n);
    EXPECT_NEAR(integral, 1.0, 1e-3) << "mu=" << mu << " sigma=" << sigma;
  }
}

TEST_F(DeepNets, TanhGaussianLogProbIsTheChangeOfVariables) {
  // log π(a) = log N(atanh a; μ, σ) − log(1 − a²), per dimension, summed over dimensions.
  const double mu0 = 0.2, s0 = 0.7, a0 = 0.7;
  const double mu1 = -0.5, s1 = 1.3, a1 = -0.95;
  const double expected = log_normal(std::atanh(a0), mu0, s0) - std::log(1.0 - a0 * a0) +
                          log_normal(std::atanh(a1), mu1, s1) - std::log(1.0 - a1 * a1);
  for (auto dtype : {torch::kFloat64, torch::kFloat32}) {
    const auto opts = torch::TensorOptions().dtype(dtype);
    const torch::Tensor mean = torch::tensor({{mu0, mu1}}, opts);
    const torch::Tensor log_std = torch::tensor({{std::log(s0), std::log(s1)}}, opts);
    const torch::Tensor action = torch::tensor({{a0, a1}}, opts);
    const double got = tanh_gaussian_log_prob_of_action(mean, log_std, action).item<double>();
    EXPECT_NEAR(got, expected, dtype == torch::kFloat64 ? 1e-10 : 1e-4);
  }
}

TEST_F(DeepNets, TanhGaussianLogProbStaysFiniteWhereTanhSaturates) {
  // In float32 tanh(20) rounds to 1, so the naive log(1 - tanh²) is -inf; the stable form gives
  // log(4) - 2|u| - 2 log(1 + exp(-2|u|)).
  const double u = 20.0, mu = 19.0, sigma = 1.0;
  const torch::Tensor got =
      tanh_gaussian_log_prob(torch::tensor({{mu}}), torch::tensor({{0.0}}), torch::tensor({{u}}));
  const double log_det = std::log(4.0) - 2.0 * u - 2.0 * std::log1p(std::exp(-2.0 * u));
  ASSERT_TRUE(std::isfinite(got.item<double>()));
  EXPECT_NEAR(got.item<double>(), log_normal(u, mu, sigma) - log_det, 1e-4);
}

TEST_F(DeepNets, FusedDrawMatchesTheTorchExpressionInValueAndGradient) {
  // Float32 CPU takes the fused node; float64 takes torch's expression (clamp, exp, tanh,
  // tanh_gaussian_log_prob) under autograd: the reference. Some raw log-stds lie outside the clip
  // range [-10, 2], where their gradient must vanish.
  const torch::Tensor mean0 = torch::randn({7, 3});
  torch::Tensor raw0 = torch::randn({7, 3});
  raw0[0][0] = -12.0;
  raw0[1][2] = 3.5;
  const torch::Tensor eps0 = torch::randn({7, 3});
  const torch::Tensor ga = torch::randn({7, 3}), gl = torch::randn({7});
  auto leaf = [](const torch::Tensor& t, bool f64) {
    return (f64 ? t.to(torch::kFloat64) : t.clone()).requires_grad_(true);
  };
  const torch::Tensor m = leaf(mean0, false), r = leaf(raw0, false);
  const torch::Tensor mr = leaf(mean0, true), rr = leaf(raw0, true);
  const ActorSample got = tanh_gaussian_draw(m, r, eps0);
  const ActorSample ref = tanh_gaussian_draw(mr, rr, eps0.to(torch::kFloat64));
  EXPECT_LE((got.action.to(torch::kFloat64) - ref.action).abs().max().item<double>(), 1e-6);
  EXPECT_LE((got.log_prob.to(torch::kFloat64) - ref.log_prob).abs().max().item<double>(), 1e-4);
  ((got.action * ga).sum() + (got.log_prob * gl).sum()).backward();
  ((ref.action * ga.to(torch::kFloat64)).sum() + (ref.log_prob * gl.to(torch::kFloat64)).sum())
      .backward();
  EXPECT_LE((m.grad().to(torch::kFloat64) - mr.grad()).abs().max().item<double>(), 1e-4);
  EXPECT_LE((r.grad().to(torch::kFloat64) - rr.grad()).abs().max().item<double>(), 1e-4);
  EXPECT_EQ(r.grad()[0][0].item<double>(), 0.0);
  EXPECT_EQ(r.grad()[1][2].item<double>(), 0.0);
  EXPECT_GT(r.grad().abs().max().item<double>(), 1e-2);
  // Only the log-prob used: the action's gradient arrives as zeros and the result still matches.
  const torch::Tensor m2 = leaf(mean0, false), mr2 = leaf(mean0, true);
  const torch::Tensor g2 =
      torch::autograd::grad({tanh_gaussian_draw(m2, raw0, eps0).log_prob.sum()}, {m2})[0];
  const torch::Tensor gr2 = torch::autograd::grad(
      {tanh_gaussian_draw(mr2, raw0.to(torch::kFloat64), eps0.to(torch::kFloat64)).log_prob.sum()},
      {mr2})[0];
  EXPECT_LE((g2.to(torch::kFloat64) - gr2).abs().max().item<double>(), 1e-4);
}

TEST_F(DeepNets, ActorSamplesAreSquashedReparameterisedAndSeedDeterministic) {
  TanhGaussianActor actor(ActorOptions{.obs_dim = 3, .act_dim = 2, .hidden = {16, 16}});
  const torch::Tensor obs = torch::randn({64, 3});
  auto g1 = at::detail::createCPUGenerator(42);
  auto g2 = at::detail::createCPUGenerator(42);
  const ActorSample s1 = actor->sample(obs, g1);
  const ActorSample s2 = actor->sample(obs, g2);
  ASSERT_EQ(s1.action.sizes(), (std::vector<std::int64_t>{64, 2}));
  ASSERT_EQ(s1.log_prob.sizes(), (std::vector<std::int64_t>{64}));
  EXPECT_TRUE(torch::equal(s1.action, s2.action));
  EXPECT_TRUE(torch::equal(s1.log_prob, s2.log_prob));
  EXPECT_LT(s1.action.abs().max().item<double>(), 1.0);
  // The sample's own log-prob matches re-evaluating it from the squashed action. In float64, and
  // only where |a| < 0.999: near ±1 atanh amplifies the rounding of tanh without bound.
  {
    actor->to(torch::kFloat64);
    const torch::Tensor obs64 = obs.to(torch::kFloat64);
    auto g3 = at::detail::createCPUGenerator(42);
    const ActorSample s64 = actor->sample(obs64, g3);
    const torch::Tensor inside = s64.action.abs().amax(1) < 0.999;
    ASSERT_GT(inside.sum().item<std::int64_t>(), 32);
    const torch::Tensor diff = (actor->log_prob(obs64, s64.action.detach()) - s64.log_prob).abs();
    EXPECT_LT(diff.masked_select(inside).max().item<double>(), 1e-6);
    actor->to(torch::kFloat32);
  }
  // Reparameterisation: the action carries gradients into the parameters.
  s1.action.sum().backward();
  double grad_norm = 0.0;
  for (const auto& p : actor->parameters()) {
    if (p.grad().defined()) grad_norm += p.grad().square().sum().item<double>();
  }
  EXPECT_GT(grad_norm, 0.0);
  // The evaluation action is tanh(mean).
  EXPECT_TRUE(
      torch::allclose(actor->deterministic_action(obs), torch::tanh(actor->forward(obs).first)));
}

TEST_F(DeepNets, ActorLogStdIsClippedToTheOfficialRange) {
  TanhGaussianActor actor(ActorOptions{.obs_dim = 2, .act_dim = 1, .hidden = {8}});
  const torch::Tensor obs = torch::randn({5, 2});
  torch::Tensor bias;
  for (const auto& item : actor->named_parameters()) {
    if (item.key() == "log_std.bias") bias = item.value();
  }
  ASSERT_TRUE(bias.defined());
  torch::NoGradGuard no_grad;
  bias.fill_(100.0);
  EXPECT_TRUE(torch::all(actor->forward(obs).second == 2.0).item<bool>());
  bias.fill_(-100.0);
  EXPECT_TRUE(torch::all(actor->forward(obs).second == -10.0).item<bool>());
}

TEST_F(DeepNets, TwinCriticGivesTwoIndependentQsAndTheirMinimum) {
  TwinCritic critic(CriticOptions{.obs_dim = 3, .act_dim = 2, .hidden = {16, 16}});
  const torch::Tensor obs = torch::randn({10, 3});
  const torch::Tensor act = torch::rand({10, 2}) * 2 - 1;
  auto [q1, q2] = critic->forward(obs, act);
  ASSERT_EQ(q1.sizes(), (std::vector<std::int64_t>{10}));
  EXPECT_FALSE(torch::allclose(q1, q2));
  EXPECT_TRUE(torch::equal(critic->min_q(obs, act), torch::min(q1, q2)));

  TwinCritic target = make_target(critic);
  auto [t1, t2] = target->forward(obs, act);
  EXPECT_TRUE(torch::equal(t1, q1));
  EXPECT_TRUE(torch::equal(t2, q2));
  for (const auto& p : target->parameters()) EXPECT_FALSE(p.requires_grad());
}

TEST_F(DeepNets, PolyakUpdateIsTheConvexCombination) {
  TwinCritic source(CriticOptions{.obs_dim = 2, .act_dim = 1, .hidden = {8}});
  TwinCritic target(CriticOptions{.obs_dim = 2, .act_dim = 1, .hidden = {8}});
  std::vector<torch::Tensor> before;
  for (const auto& p : target->parameters()) before.push_back(p.detach().clone());
  polyak_update(*target, *source, kDefaultPolyakTau);
  const auto tp = target->parameters();
  const auto sp = source->parameters();
  for (std::size_t i = 0; i < tp.size(); ++i) {
    const torch::Tensor expected =
        (1.0 - kDefaultPolyakTau) * before[i] + kDefaultPolyakTau * sp[i];
    EXPECT_LE((tp[i] - expected).abs().max().item<double>(), 1e-6);  // float32 rounding
  }
  hard_update(*target, *source);
  for (std::size_t i = 0; i < tp.size(); ++i) EXPECT_TRUE(torch::equal(tp[i], sp[i]));

  TwinCritic other(CriticOptions{.obs_dim = 3, .act_dim = 1, .hidden = {8}});
  EXPECT_THROW(polyak_update(*other, *source, 0.5), maxinfo::Error);
  EXPECT_THROW(polyak_update(*target, *source, 1.5), maxinfo::Error);
}

TEST_F(DeepNets, ActorTargetIsAFrozenEqualCopy) {
  TanhGaussianActor actor(ActorOptions{.obs_dim = 3, .act_dim = 2, .hidden = {8, 8}});
  TanhGaussianActor target = make_target(actor);
  const torch::Tensor obs = torch::randn({4, 3});
  EXPECT_TRUE(torch::equal(target->deterministic_action(obs), actor->deterministic_action(obs)));
  for (const auto& p : target->parameters()) EXPECT_FALSE(p.requires_grad());
}

// FusedAdam follows torch::optim::Adam step for step (same gradients, both bias corrections), keeps
// untouched a parameter with no gradient, and round-trips its state through an archive.
TEST_F(DeepNets, FusedAdamMatchesTorchAdam) {
  const std::vector<std::int64_t> shapes[] = {{300, 70}, {70}, {5, 3, 2}};
  std::vector<torch::Tensor> ours, theirs;
  for (const auto& shape : shapes) {
    const torch::Tensor init = torch::randn(shape);
    ours.push_back(init.clone().requires_grad_(true));
    theirs.push_back(init.clone().requires_grad_(true));
  }
  AdamSettings settings;
  settings.learning_rate = 1e-2;
  FusedAdam fused(ours, settings);
  torch::optim::Adam reference(theirs, torch::optim::AdamOptions(1e-2));
  const torch::Tensor frozen = ours[1].detach().clone();
  for (int step = 0; step < 20; ++step) {
    fused.zero_grad();
    reference.zero_grad();
    for (std::size_t i = 0; i < ours.size(); ++i) {
      if (i == 1 && step < 10) continue;  // no gradient yet: Adam leaves it alone
      const torch::Tensor g = torch::randn(ours[i].sizes()) * (1.0 + step);
      ours[i].mutable_grad() = g.clone();
      theirs[i].mutable_grad() = g.clone();
    }
    fused.step();
    reference.step();
    if (step == 9) {
      EXPECT_TRUE(torch::equal(ours[1], frozen));
    }
  }
  EXPECT_EQ(fused.steps(), 20);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    // float32 rounding of a few operations per step, on steps of size about lr
    EXPECT_LE((ours[i] - theirs[i]).abs().max().item<double>(), 1e-5) << i;
  }
  // (each step moves a weight by about lr = 1e-2, so a wrong bias correction or eps placement
  // would be far outside 1e-5)
  // save / load: a fresh optimiser continues exactly as the original
  torch::serialize::OutputArchive out;
  fused.save(out);
  std::stringstream buffer;
  out.save_to(buffer);
  std::vector<torch::Tensor> copy;
  for (const auto& p : ours) copy.push_back(p.detach().clone().requires_grad_(true));
  FusedAdam restored(copy, settings);
  torch::serialize::InputArchive in;
  in.load_from(buffer);
  restored.load(in);
  EXPECT_EQ(restored.steps(), 20);
  for (std::size_t i = 0; i < ours.size(); ++i) {
    const torch::Tensor g = torch::randn(ours[i].sizes());
    ours[i].mutable_grad() = g.clone();
    copy[i].mutable_grad() = g.clone();
  }
  fused.step();
  restored.step();
  for (std::size_t i = 0; i < ours.size(); ++i) EXPECT_TRUE(torch::equal(ours[i], copy[i]));
  std::vector<torch::Tensor> wrong{torch::zeros({3}, torch::requires_grad())};
  FusedAdam mismatched(wrong, settings);
  torch::serialize::InputArchive again;
  std::stringstream buffer2;
  out.save_to(buffer2);
  again.load_from(buffer2);
  EXPECT_THROW(mismatched.load(again), maxinfo::Error);
  EXPECT_THROW(FusedAdam({torch::zeros({2})}, settings), maxinfo::Error);  // no requires_grad
}

}  // namespace
}  // namespace maxinfo::deep
