// The batched dynamics ensemble and its information gain (docs/theory.md §1.5, §5.3).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <iostream>
#include <sstream>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/ensemble.hpp"

namespace maxinfo::deep {
namespace {

// One thread and a fixed global seed: results must not depend on scheduling.
class DeepNetsEnsemble : public ::testing::Test {
 protected:
  void SetUp() override {
    at::set_num_threads(1);
    torch::manual_seed(0);
  }
};

// Member e alone, one matrix product per layer: the per-member loop the batched code replaces.
torch::Tensor member_forward(const Ensemble& ens, std::int64_t e, const torch::Tensor& x) {
  torch::Tensor h = x;
  const auto& w = ens->weights();
  const auto& b = ens->biases();
  for (std::size_t l = 0; l < w.size(); ++l) {
    h = torch::matmul(h, w[l][e]) + b[l][e];
    if (l + 1 < w.size()) h = torch::silu(h);
  }
  return h;
}

TEST_F(DeepNetsEnsemble, BatchedMembersEqualAPerMemberLoop) {
  Ensemble ens(EnsembleOptions{.obs_dim = 4, .act_dim = 2, .members = 5, .hidden = {32, 32}});
  ASSERT_EQ(ens->weights().size(), 3u);
  EXPECT_EQ(ens->weights()[0].sizes(), (std::vector<std::int64_t>{5, 6, 32}));
  const torch::Tensor shared = torch::randn({16, 6});
  const torch::Tensor per_member = torch::randn({5, 16, 6});
  const torch::Tensor out_shared = ens->forward_normalized(shared);
  const torch::Tensor out_each = ens->forward_normalized(per_member);
  ASSERT_EQ(out_shared.sizes(), (std::vector<std::int64_t>{5, 16, 5}));
  for (std::int64_t e = 0; e < 5; ++e) {
    EXPECT_LE((out_shared[e] - member_forward(ens, e, shared)).abs().max().item<double>(), 1e-5);
    EXPECT_LE((out_each[e] - member_forward(ens, e, per_member[e])).abs().max().item<double>(),
              1e-5);
  }
  // Members are initialised independently, so they disagree.
  EXPECT_GT((out_shared[0] - out_shared[1]).abs().max().item<double>(), 1e-2);
}

TEST_F(DeepNetsEnsemble, InformationGainFollowsTheFormulaAndItsSwitches) {
  // E = 3, B = 2, D = 2 hand-made predictions; population variance over members.
  const torch::Tensor mu = torch::tensor(
      {{{0.0, 1.0}, {2.0, 2.0}}, {{0.003, 1.0}, {2.0, 2.0}}, {{0.0, 1.006}, {2.0, 2.0}}},
      torch::kFloat64);
  // Row 0: dim 0 values (0, .003, 0) → var 2e-6; dim 1 (1, 1, 1.006) → var 8e-6. Row 1: var 0.
  const double g0 = std::log1p(2e-6 / 1e-6), g1 = std::log1p(8e-6 / 1e-6);
  EnsembleOptions o{.obs_dim = 1, .act_dim = 1, .members = 3, .hidden = {4}};
  const Ensemble mean_ig(o);
  torch::Tensor ig = mean_ig->information_gain_from_predictions(mu);
  EXPECT_NEAR(ig[0].item<double>(), 0.5 * (g0 + g1), 1e-9);
  EXPECT_EQ(ig[1].item<double>(), 0.0);
  o.aggregation = InfoGainAggregation::sum;
  o.half = true;
  const Ensemble half_sum(o);
  ig = half_sum->information_gain_from_predictions(mu);
  EXPECT_NEAR(ig[0].item<double>(), 0.5 * (g0 + g1), 1e-9);
  o.half = false;
  o.noise_std = 2e-3;
  const Ensemble sum_wide(o);
  ig = sum_wide->information_gain_from_predictions(mu);
  EXPECT_NEAR(ig[0].item<double>(), std::log1p(2e-6 / 4e-6) + std::log1p(8e-6 / 4e-6), 1e-9);
}

TEST_F(DeepNetsEnsemble, InformationGainFastPathMatchesTheFormulaAndItsGradient) {
  // Float32 CPU predictions take a hand-written pass (value and gradient); float64 takes the torch
  // expression of the formula, which autograd differentiates: the reference.
  const torch::Tensor mu = 1e-3 * torch::randn({5, 7, 4});  // spreads comparable to σ_n
  const torch::Tensor up = torch::randn({7});
  for (const InfoGainAggregation agg : {InfoGainAggregation::mean, InfoGainAggregation::sum}) {
    for (const bool half : {false, true}) {
      EnsembleOptions o{.obs_dim = 3, .act_dim = 1, .members = 5, .hidden = {4}};
      o.aggregation = agg;
      o.half = half;
      o.noise_std = 2e-3;
      const Ensemble ens(o);
      const torch::Tensor p32 = mu.clone().requires_grad_(true);
      const torch::Tensor p64 = mu.to(torch::kFloat64).requires_grad_(true);
      const torch::Tensor ig32 = ens->information_gain_from_predictions(p32);
      const torch::Tensor ig64 = ens->information_gain_from_predictions(p64);
      ASSERT_EQ(ig32.scalar_type(), torch::kFloat);
      EXPECT_GT(ig64.min().item<double>(), 0.01);
      EXPECT_LE((ig32.to(torch::kFloat64) - ig64).abs().max().item<double>(),
                1e-5 * ig64.abs().max().item<double>());
      const torch::Tensor g32 = torch::autograd::grad({(ig32 * up).sum()}, {p32})[0];
      const torch::Tensor g64 =
          torch::autograd::grad({(ig64 * up.to(torch::kFloat64)).sum()}, {p64})[0];
      EXPECT_LE((g32.to(torch::kFloat64) - g64).abs().max().item<double>(),
                1e-4 * g64.abs().max().item<double>());
    }
  }
}

// A small fixed data set: s in [-1, 1]³, a in [-1, 1], s' = s + 0.1 sin(2s + a), r = cos(s_0) a.
struct Data {
  torch::Tensor obs, act, next_obs, reward;
};
Data make_data(std::int64_t n) {
  Data d;
  d.obs = torch::rand({n, 3}) * 2 - 1;
  d.act = torch::rand({n, 1}) * 2 - 1;
  d.next_obs = d.obs + 0.1 * torch::sin(2 * d.obs + d.act);
  d.reward = torch::cos(d.obs.select(1, 0)) * d.act.squeeze(1);
  return d;
}

TEST_F(DeepNetsEnsemble, InformationGainIsNonNegativeAndFallsWhereTheEnsembleTrained) {
  // Default training settings (Adam 3e-4, σ_n = 1e-3, mean over dimensions); smaller members.
  Ensemble ens(EnsembleOptions{.obs_dim = 3, .act_dim = 1, .members = 5, .hidden = {64, 64}});
  const Data d = make_data(128);
  // Fit the normalisers first, so "before" and "after" measure in the same units (train_step
  // merges the same batch again, which leaves mean and std unchanged).
  ens->input_normalizer()->update(torch::cat({d.obs, d.act}, 1));
  ens->output_normalizer()->update(torch::cat({d.next_obs - d.obs, d.reward.unsqueeze(1)}, 1));
  // Far-away inputs: states five units outside the training box.
  const torch::Tensor far_obs = torch::rand({128, 3}) * 2 + 5;
  const torch::Tensor far_act = torch::rand({128, 1}) * 2 - 1;
  torch::Tensor ig_before, ig_far_before, var_before;
  {
    torch::NoGradGuard no_grad;
    var_before = ens->forward(d.obs, d.act).var(0, false).mean();
    ig_before = ens->information_gain(d.obs, d.act);
    ig_far_before = ens->information_gain(far_obs, far_act);
  }
  EXPECT_GE(ig_before.min().item<double>(), 0.0);
  EXPECT_GE(ig_far_before.min().item<double>(), 0.0);

  const int kSteps = 500;
  double first_loss = 0.0, last_loss = 0.0;
  for (int step = 0; step < kSteps; ++step) {
    const double loss = ens->train_step(d.obs, d.act, d.next_obs, d.reward).item<double>();
    if (step == 0) first_loss = loss;
    last_loss = loss;
  }
  EXPECT_LT(last_loss, 0.2 * first_loss);
  torch::NoGradGuard no_grad;
  const torch::Tensor ig_after = ens->information_gain(d.obs, d.act);
  const torch::Tensor ig_far_after = ens->information_gain(far_obs, far_act);
  const double before = ig_before.mean().item<double>();
  const double after = ig_after.mean().item<double>();
  const double far = ig_far_after.mean().item<double>();
  const double var_ratio =
      (ens->forward(d.obs, d.act).var(0, false).mean() / var_before).item<double>();
  RecordProperty("ig_before", std::to_string(before));
  RecordProperty("ig_after", std::to_string(after));
  RecordProperty("ig_far_after", std::to_string(far));
  std::cout << "IG mean: before " << before << ", after " << after << ", far " << far
            << "; var ratio " << var_ratio << "; loss " << first_loss << " -> " << last_loss
            << "\n";
  EXPECT_GE(ig_after.min().item<double>(), 0.0);
  // With σ_n² = 1e-6 the log compresses: the members' variance on the training inputs falls more
  // than tenfold (measured: 28×, IG 10.0 → 6.7), which moves the IG by about a third.
  EXPECT_LT(var_ratio, 0.1);
  EXPECT_LT(after, 0.75 * before);
  // Away from the data the members still disagree (measured: IG 15.0).
  EXPECT_GT(far, 1.5 * after);
  EXPECT_GT(far, before);
}

TEST_F(DeepNetsEnsemble, InformationGainIsDifferentiableInTheAction) {
  Ensemble ens(EnsembleOptions{.obs_dim = 3, .act_dim = 2, .hidden = {16, 16}});
  const torch::Tensor obs = torch::randn({8, 3});
  const torch::Tensor act = (torch::rand({8, 2}) * 2 - 1).requires_grad_(true);
  ens->information_gain(obs, act).sum().backward();
  ASSERT_TRUE(act.grad().defined());
  EXPECT_TRUE(torch::isfinite(act.grad()).all().item<bool>());
  EXPECT_GT(act.grad().abs().sum().item<double>(), 0.0);
}

// information_gain_pair's hand-written backward (over the first B rows only) gives the values of
// two separate passes and autograd's gradient in the action, for both hidden activations, with
// the input normaliser away from the identity; it leaves the ensemble's weights without gradients.
TEST_F(DeepNetsEnsemble, InformationGainPairMatchesAutogradOnSeparatePasses) {
  for (const Activation act : {Activation::silu, Activation::relu}) {
    Ensemble ens(EnsembleOptions{
        .obs_dim = 3, .act_dim = 2, .members = 4, .hidden = {16, 12}, .activation = act});
    ens->input_normalizer()->update(torch::randn({50, 5}) * 3 + 1);
    const torch::Tensor obs = torch::randn({9, 3});
    const torch::Tensor other = torch::rand({9, 2}) * 2 - 1;
    const torch::Tensor a0 = torch::rand({9, 2}) * 2 - 1;
    const torch::Tensor mine = a0.clone().requires_grad_(true);
    const torch::Tensor ref = a0.clone().requires_grad_(true);
    const torch::Tensor weights = torch::randn({9});  // a non-uniform upstream gradient
    const auto [ig, other_ig] = ens->information_gain_pair(obs, mine, other);
    EXPECT_FALSE(other_ig.requires_grad());
    const torch::Tensor g_mine = torch::autograd::grad({(ig * weights).sum()}, {mine})[0];
    const torch::Tensor ig_ref = ens->information_gain(obs, ref);
    const torch::Tensor g_ref = torch::autograd::grad({(ig_ref * weights).sum()}, {ref})[0];
    EXPECT_LE((ig - ig_ref).abs().max().item<double>(), 1e-4);  // float32, IG about 10
    {
      torch::NoGradGuard no_grad;
      EXPECT_LE((other_ig - ens->information_gain(obs, other)).abs().max().item<double>(), 1e-4);
    }
    EXPECT_GT(g_ref.abs().max().item<double>(), 1e-3);
    EXPECT_LE((g_mine - g_ref).abs().max().item<double>(), 1e-4 * g_ref.abs().max().item<double>());
    for (const auto& w : ens->weights()) EXPECT_FALSE(w.grad().defined());
  }
}

TEST_F(DeepNetsEnsemble, SplitTrainStepOnlyReadsUntilAppliedAndEqualsTheWholeStep) {
  // train_gradient must leave everything the bonus reads (weights, normalisers) untouched, so it
  // can run beside the SAC step; applying it afterwards must equal train_step bit for bit.
  const EnsembleOptions o{.obs_dim = 3, .act_dim = 1, .members = 4, .hidden = {16}};
  torch::manual_seed(5);
  Ensemble whole(o);
  torch::manual_seed(5);
  Ensemble split(o);
  for (int step = 0; step < 3; ++step) {
    const Data d = make_data(32);
    const torch::Tensor loss_whole = whole->train_step(d.obs, d.act, d.next_obs, d.reward);
    std::vector<torch::Tensor> before;
    for (const auto& p : split->parameters()) before.push_back(p.detach().clone());
    for (const auto& b : split->buffers()) before.push_back(b.detach().clone());
    const auto pending = split->train_gradient(d.obs, d.act, d.next_obs, d.reward);
    std::size_t i = 0;
    for (const auto& p : split->parameters()) EXPECT_TRUE(torch::equal(p, before[i++]));
    for (const auto& b : split->buffers()) EXPECT_TRUE(torch::equal(b, before[i++]));
    const torch::Tensor loss_split = split->apply_train_step(pending);
    EXPECT_TRUE(torch::equal(loss_whole, loss_split));
    const auto pw = whole->parameters(), ps = split->parameters();
    for (std::size_t k = 0; k < pw.size(); ++k) EXPECT_TRUE(torch::equal(pw[k], ps[k])) << k;
    const auto bw = whole->buffers(), bs = split->buffers();
    for (std::size_t k = 0; k < bw.size(); ++k) EXPECT_TRUE(torch::equal(bw[k], bs[k])) << k;
    // the step moved the weights, so equality above is not vacuous
    EXPECT_FALSE(torch::equal(pw.front(), before.front()));
  }
}

TEST_F(DeepNetsEnsemble, StateWithNormalisersRoundTripsAndPredictIsInRawUnits) {
  Ensemble ens(EnsembleOptions{.obs_dim = 3, .act_dim = 1, .hidden = {16}});
  const Data d = make_data(64);
  for (int i = 0; i < 5; ++i) ens->train_step(d.obs, d.act, d.next_obs, d.reward);
  EXPECT_DOUBLE_EQ(ens->input_normalizer()->count(), 5 * 64.0);
  std::stringstream bytes;
  torch::save(ens, bytes);
  torch::manual_seed(99);
  Ensemble restored(EnsembleOptions{.obs_dim = 3, .act_dim = 1, .hidden = {16}});
  torch::load(restored, bytes);
  torch::NoGradGuard no_grad;
  EXPECT_TRUE(
      torch::equal(restored->information_gain(d.obs, d.act), ens->information_gain(d.obs, d.act)));
  EXPECT_TRUE(
      torch::equal(restored->output_normalizer()->mean(), ens->output_normalizer()->mean()));
  const torch::Tensor raw = ens->predict(d.obs, d.act);
  const torch::Tensor norm = ens->forward(d.obs, d.act);
  EXPECT_TRUE(torch::allclose(ens->output_normalizer()->normalize(raw), norm, 1e-4, 1e-5));
}

// One member is allowed (a single forward model: the curiosity bonus), and its information gain
// is zero; no member, or no noise, is refused.
TEST_F(DeepNetsEnsemble, RejectsSettingsWithoutMembersOrNoise) {
  Ensemble single(EnsembleOptions{.obs_dim = 3, .act_dim = 1, .members = 1, .hidden = {8}});
  EXPECT_EQ(single->information_gain(torch::randn({4, 3}), torch::randn({4, 1}))
                .abs()
                .max()
                .item<double>(),
            0.0);
  EXPECT_THROW(Ensemble(EnsembleOptions{.obs_dim = 3, .act_dim = 1, .members = 0}),
               maxinfo::UsageError);
  EXPECT_THROW(Ensemble(EnsembleOptions{.obs_dim = 3, .act_dim = 1, .noise_std = 0.0}),
               maxinfo::UsageError);
}

}  // namespace
}  // namespace maxinfo::deep
