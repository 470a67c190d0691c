// The batched critics of REDQ and DroQ (docs/theory.md §5.10): each critic is the MLP its weights
// describe, dropout is active and drawn from the given generator, LayerNorm is applied.
#include <ATen/CPUGeneratorImpl.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/critic_ensemble.hpp"

namespace maxinfo::deep {
namespace {

// Critic n of the ensemble computed by hand from its named parameters, one row at a time.
double by_hand(CriticEnsemble& c, std::int64_t n, const torch::Tensor& x) {
  const auto params = c->named_parameters();
  torch::Tensor h = x.unsqueeze(0);  // [1, in]
  const std::size_t layers = c->options().hidden.size() + 1;
  for (std::size_t l = 0; l < layers; ++l) {
    const std::string id = std::to_string(l);
    h = h.matmul(params["w" + id][n]) + params["b" + id][n];
    if (l + 1 == layers) break;
    if (c->options().layer_norm) {
      const torch::Tensor mean = h.mean(-1, true);
      const torch::Tensor var = (h - mean).square().mean(-1, true);
      h = (h - mean) / (var + 1e-5).sqrt() * params["ln_gain" + id][n] + params["ln_bias" + id][n];
    }
    h = h.clamp_min(0.0);
  }
  return h.item<double>();
}

TEST(CriticEnsemble, EachCriticIsTheMlpOfItsWeightsAndTheyDiffer) {
  at::set_num_threads(1);
  torch::manual_seed(1);
  for (bool ln : {false, true}) {
    CriticEnsemble c(CriticEnsembleOptions{
        .obs_dim = 3, .act_dim = 2, .critics = 4, .hidden = {8, 6}, .layer_norm = ln});
    {  // LayerNorm's gain and bias away from 1 and 0, so the test sees them
      torch::NoGradGuard no_grad;
      for (auto& p : c->named_parameters())
        if (p.key().rfind("ln_", 0) == 0) p.value().add_(torch::randn_like(p.value()) * 0.3);
    }
    const torch::Tensor obs = torch::randn({5, 3}), act = torch::rand({5, 2}) * 2 - 1;
    const torch::Tensor q = c->forward(obs, act);
    ASSERT_EQ(q.sizes(), (std::vector<std::int64_t>{4, 5}));
    const torch::Tensor x = torch::cat({obs, act}, -1);
    for (std::int64_t n = 0; n < 4; ++n)
      for (std::int64_t b = 0; b < 5; ++b)
        EXPECT_NEAR(q[n][b].item<double>(), by_hand(c, n, x[b]), 1e-5) << n << " " << b;
    EXPECT_GT((q[0] - q[1]).abs().max().item<double>(), 1e-3);  // independent initialisations
  }
}

// LayerNorm makes each critic invariant to a positive scale of its first layer (without it the
// output changes): the property that says the normalisation is applied.
TEST(CriticEnsemble, LayerNormIsAppliedAfterEachHiddenLayer) {
  torch::manual_seed(2);
  for (bool ln : {false, true}) {
    CriticEnsemble c(CriticEnsembleOptions{
        .obs_dim = 3, .act_dim = 1, .critics = 2, .hidden = {16, 16}, .layer_norm = ln});
    const torch::Tensor obs = torch::randn({7, 3}), act = torch::rand({7, 1});
    const torch::Tensor before = c->forward(obs, act);
    {
      torch::NoGradGuard no_grad;
      c->named_parameters()["w0"].mul_(3.0);
      c->named_parameters()["b0"].mul_(3.0);
    }
    const double change = (c->forward(obs, act) - before).abs().max().item<double>();
    if (ln) {
      EXPECT_LT(change, 1e-4);
    } else {
      EXPECT_GT(change, 1e-2);
    }
  }
}

// Dropout is active on every evaluation, its masks drawn from the generator (the same state gives
// the same output; another state another), with the kept units scaled by 1 / (1 - p).
TEST(CriticEnsemble, DropoutIsActiveAndDrawnFromTheGenerator) {
  torch::manual_seed(3);
  CriticEnsemble c(CriticEnsembleOptions{
      .obs_dim = 3, .act_dim = 1, .critics = 2, .hidden = {64}, .dropout = 0.5});
  const torch::Tensor obs = torch::randn({4, 3}), act = torch::rand({4, 1});
  at::Generator g = at::make_generator<at::CPUGeneratorImpl>(7);
  at::Generator same = g.clone();
  const torch::Tensor a = c->forward(obs, act, g), b = c->forward(obs, act, same);
  EXPECT_TRUE(torch::equal(a, b));
  const torch::Tensor other = c->forward(obs, act, g);
  EXPECT_GT((a - other).abs().max().item<double>(), 1e-4);
  // The mean over many masks approaches the dropout-free network (inverted dropout's scaling) on
  // the last layer's input; the output is linear in it, so its mean does too.
  CriticEnsemble plain(CriticEnsembleOptions{
      .obs_dim = 3, .act_dim = 1, .critics = 2, .hidden = {64}, .dropout = 0.0});
  {
    torch::NoGradGuard no_grad;
    for (auto& p : plain->named_parameters()) p.value().copy_(c->named_parameters()[p.key()]);
  }
  torch::Tensor sum = torch::zeros_like(a);
  const int draws = 4000;
  for (int i = 0; i < draws; ++i) sum += c->forward(obs, act, g).detach();
  const torch::Tensor reference = plain->forward(obs, act);
  EXPECT_LT((sum / draws - reference).abs().max().item<double>(),
            0.05 * reference.abs().max().item<double>() + 0.02);
  EXPECT_THROW(CriticEnsemble(CriticEnsembleOptions{.obs_dim = 3, .act_dim = 1, .dropout = 1.0}),
               UsageError);
}

// REDQ's target evaluates only the M drawn critics: forward_members' rows equal forward's rows of
// those critics bit for bit (each critic's products are its own), at REDQ's sizes; a dropout
// ensemble refuses (its masks would depend on how many critics run).
TEST(CriticEnsemble, MembersAreForwardsRowsBitForBit) {
  torch::manual_seed(4);
  CriticEnsemble c(CriticEnsembleOptions{.obs_dim = 5, .act_dim = 2, .critics = 10});
  const torch::Tensor obs = torch::randn({256, 5}), act = torch::randn({256, 2});
  torch::NoGradGuard no_grad;
  const torch::Tensor all = c->forward(obs, act);
  const torch::Tensor members = torch::tensor(std::vector<std::int64_t>{7, 2});
  const torch::Tensor some = c->forward_members(obs, act, members);
  ASSERT_EQ(some.sizes(), (std::vector<std::int64_t>{2, 256}));
  EXPECT_TRUE(torch::equal(some[0], all[7]));
  EXPECT_TRUE(torch::equal(some[1], all[2]));
  EXPECT_FALSE(torch::equal(some[0], all[2]));
  CriticEnsemble dropped(
      CriticEnsembleOptions{.obs_dim = 5, .act_dim = 2, .critics = 10, .dropout = 0.1});
  EXPECT_THROW(dropped->forward_members(obs, act, members), UsageError);
}

// REDQ's critic step (deep/agents/sac.cpp) runs critic by critic; its gradients and losses must
// be the batched graph's, bit for bit, or resumed and fresh REDQ runs would drift apart.
TEST(CriticEnsemble, CriticByCriticSquaredErrorIsTheBatchedGraphsBitForBit) {
  for (const bool layer_norm : {false, true}) {
    torch::manual_seed(5);
    CriticEnsemble c(
        CriticEnsembleOptions{.obs_dim = 5, .act_dim = 2, .critics = 10, .layer_norm = layer_norm});
    const torch::Tensor obs = torch::randn({256, 5}), act = torch::randn({256, 2});
    const torch::Tensor y = torch::randn({256});
    const torch::Tensor batched_loss = (c->forward(obs, act) - y.unsqueeze(0)).square().mean(1);
    batched_loss.sum().backward();
    std::vector<torch::Tensor> expected;
    for (const torch::Tensor& p : c->parameters()) {
      expected.push_back(p.grad().clone());
      p.mutable_grad().reset();
    }
    torch::Tensor q0;
    const torch::Tensor terms = c->backward_squared_error(obs, act, y, &q0);
    ASSERT_EQ(terms.sizes(), (std::vector<std::int64_t>{10}));
    EXPECT_TRUE(torch::equal(terms, batched_loss.detach())) << "layer_norm " << layer_norm;
    EXPECT_TRUE(torch::equal(terms.sum(), batched_loss.detach().sum()));
    EXPECT_TRUE(torch::equal(q0, c->forward(obs, act)[0].detach()));
    const auto params = c->parameters();
    for (std::size_t k = 0; k < params.size(); ++k) {
      EXPECT_TRUE(torch::equal(params[k].grad(), expected[k])) << "parameter " << k;
    }
    // A second call adds to the gradients already there, as backward() does.
    c->backward_squared_error(obs, act, y, nullptr);
    for (std::size_t k = 0; k < params.size(); ++k) {
      EXPECT_TRUE(torch::equal(params[k].grad(), expected[k] + expected[k])) << "parameter " << k;
    }
  }
  CriticEnsemble dropped(
      CriticEnsembleOptions{.obs_dim = 5, .act_dim = 2, .critics = 3, .dropout = 0.1});
  EXPECT_THROW(dropped->backward_squared_error(torch::randn({4, 5}), torch::randn({4, 2}),
                                               torch::randn({4}), nullptr),
               UsageError);
}

}  // namespace
}  // namespace maxinfo::deep
