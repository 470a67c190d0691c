// The exploration bonuses: each against a closed form or a property, every bonus on every agent
// that takes one (trains, checkpoints, resumes bit for bit), the registry's refusals, and the
// test-only squared-action bonus registered from tests/cli/squared_action_bonus.cpp alone (one
// file, one registration; the CLI tests run it through maxinfo-deep-test-agent too).
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cmath>
#include <sstream>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/ensemble_bonus.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/train/trainer.hpp"

namespace maxinfo::deep {
namespace {

// A small agent block with bonus (networks too small to learn, large enough to test).
YAML::Node small_agent(const std::string& agent, const std::string& bonus) {
  YAML::Node a = agent_defaults();
  a["name"] = agent;
  a["bonus"] = bonus;
  a["hidden"] = YAML::Load("[16, 16]");
  a["ensemble"]["hidden"] = YAML::Load("[16]");
  a["ensemble"]["members"] = 3;
  a["curiosity"]["hidden"] = YAML::Load("[16]");
  a["rnd"]["hidden"] = YAML::Load("[16]");
  a["rnd"]["embedding"] = 4;
  a["rnd_disagreement"]["hidden"] = YAML::Load("[16]");
  a["rnd_disagreement"]["target_hidden"] = YAML::Load("[8]");
  // A transition bonus cannot be tuned (refused, tested below).
  if (agent == "maxinfosac" && find_bonus(bonus)->info.transition) a["beta"]["tune"] = false;
  return a;
}

TransitionBatch batch_of(std::int64_t b, std::int64_t obs, std::int64_t act, std::uint64_t seed) {
  torch::manual_seed(seed);
  return {torch::randn({b, obs}), torch::rand({b, act}) * 2 - 1, torch::randn({b}),
          torch::randn({b, obs}), torch::zeros({b})};
}

std::unique_ptr<BonusModel> model_of(const std::string& bonus, std::int64_t obs, std::int64_t act,
                                     std::uint64_t seed = 3) {
  return parse_bonus(small_agent("sac-intrinsic", bonus))
      .make(obs, act, c10::Device(c10::kCPU), seed);
}

torch::Tensor trained_step(BonusModel& m, const TransitionBatch& batch) {
  return m.apply(m.gradient(batch));
}

std::string refusal(const YAML::Node& agent) {
  try {
    parse_agent(agent);
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(accepted)";
}

const std::vector<std::string>& builtin_bonuses() {
  static const std::vector<std::string> names = {"information-gain", "disagreement", "curiosity",
                                                 "rnd", "rnd-disagreement"};
  return names;
}

// disagreement = agg_d of the population std over the members of the ensemble's normalised
// predictions, computed here by loops; the unbiased std (a wrong variant) differs by
// sqrt(E / (E - 1)) = 1.22 at E = 3.
TEST(Bonuses, DisagreementIsThePopulationStdOfTheMembersAggregated) {
  torch::set_num_threads(1);
  const TransitionBatch batch = batch_of(6, 3, 2, 5);
  for (const std::string agg : {"mean", "sum", "max"}) {
    YAML::Node a = small_agent("sac-intrinsic", "disagreement");
    a["disagreement"]["aggregate"] = agg;
    auto model = parse_bonus(a).make(3, 2, c10::Device(c10::kCPU), 7);
    trained_step(*model, batch);  // non-trivial normalisers
    auto& ens = dynamic_cast<EnsembleBonus&>(*model).ensemble();
    const torch::Tensor pred = ens->forward(batch.obs, batch.action).detach().to(torch::kFloat64);
    const torch::Tensor u = model->value(batch.obs, batch.action).detach();
    const auto e_n = pred.size(0), b_n = pred.size(1), d_n = pred.size(2);
    for (std::int64_t b = 0; b < b_n; ++b) {
      double combined = agg == "max" ? -1.0 : 0.0;
      for (std::int64_t d = 0; d < d_n; ++d) {
        double mean = 0, ss = 0;
        for (std::int64_t e = 0; e < e_n; ++e) mean += pred[e][b][d].item<double>() / e_n;
        for (std::int64_t e = 0; e < e_n; ++e)
          ss += std::pow(pred[e][b][d].item<double>() - mean, 2);
        const double sd = std::sqrt(ss / e_n);
        combined = agg == "max" ? std::max(combined, sd) : combined + sd;
      }
      if (agg == "mean") combined /= static_cast<double>(d_n);
      EXPECT_NEAR(u[b].item<double>(), combined, 1e-5 * (1 + combined)) << agg << " row " << b;
    }
  }
}

// Curiosity's mean over a batch is the forward model's own MSE on it: after a step on A the
// model's statistics are A's, and merging A again leaves them unchanged, so the loss the next
// step reports is the MSE at those statistics.
TEST(Bonuses, CuriosityIsTheForwardModelsSquaredError) {
  torch::set_num_threads(1);
  const TransitionBatch a = batch_of(64, 3, 1, 8);
  auto model = model_of("curiosity", 3, 1);
  trained_step(*model, a);
  const double u = model->transition_value(a).mean().item<double>();
  const double mse = model->gradient(a).loss.item<double>();
  EXPECT_NEAR(u, mse, 1e-5 * mse);
  EXPECT_GT(u, 0.0);
  // Defined only on stored transitions: the state-action value is the program's mistake.
  EXPECT_THROW(model->value(a.obs, a.action), Error);
}

// Every tensor of an archive, its sub-archives included, in key order.
std::vector<torch::Tensor> all_tensors(torch::serialize::InputArchive& archive) {
  std::vector<torch::Tensor> out;
  for (const std::string& k : archive.keys()) {
    torch::Tensor t;
    torch::serialize::InputArchive sub;
    if (archive.try_read(k, t)) {
      out.push_back(t.clone());
    } else if (archive.try_read(k, sub)) {
      for (const torch::Tensor& u : all_tensors(sub)) out.push_back(u);
    }
  }
  return out;
}

// RND's error falls on states seen again and again and stays high on states never seen, and the
// target network never changes (its checkpointed weights are identical before and after training).
TEST(Bonuses, RndErrorFallsOnSeenStatesAndItsTargetNeverChanges) {
  torch::set_num_threads(1);
  // Seen: 8 states, again and again; unseen: 64 fresh states of the same distribution.
  TransitionBatch seen = batch_of(64, 3, 1, 9);
  seen.next_obs = seen.next_obs.slice(0, 0, 8).repeat({8, 1});
  const TransitionBatch unseen = batch_of(64, 3, 1, 10);
  YAML::Node block = small_agent("sac-intrinsic", "rnd");
  block["rnd"]["hidden"] = YAML::Load("[64, 64]");
  block["rnd"]["learning_rate"] = 0.001;
  auto model = parse_bonus(block).make(3, 1, c10::Device(c10::kCPU), 3);
  auto target_weights = [&] {
    torch::serialize::OutputArchive out;
    model->save(out, "rnd");
    std::stringstream s;
    out.save_to(s);
    torch::serialize::InputArchive in, m, target;
    in.load_from(s);
    in.read("rnd/module", m);
    m.read("target", target);
    return all_tensors(target);
  };
  const std::vector<torch::Tensor> before = target_weights();
  ASSERT_FALSE(before.empty());
  // The raw training MSE on the seen states falls; u (over the running std, the same for both
  // sets at any one time) falls on them relative to the unseen ones.
  const double loss_start = trained_step(*model, seen).item<double>();
  const double ratio_start = model->transition_value(unseen).mean().item<double>() /
                             model->transition_value(seen).mean().item<double>();
  torch::Tensor loss;
  for (int i = 0; i < 400; ++i) loss = trained_step(*model, seen);
  const double ratio_end = model->transition_value(unseen).mean().item<double>() /
                           model->transition_value(seen).mean().item<double>();
  EXPECT_LT(loss.item<double>(), 0.2 * loss_start);
  EXPECT_GT(ratio_end, 4.0 * ratio_start);
  const std::vector<torch::Tensor> after = target_weights();
  ASSERT_EQ(before.size(), after.size());
  for (std::size_t i = 0; i < before.size(); ++i) EXPECT_TRUE(torch::equal(before[i], after[i]));
  // u depends on the state reached alone.
  EXPECT_TRUE(torch::equal(model->value(seen.next_obs, seen.action),
                           model->value(seen.next_obs, -seen.action)));
}

// The official code's RND: its heads learn the same fixed target, so their spread falls on the
// state-actions trained on and stays on others; it depends on the action (with a gradient).
TEST(Bonuses, RndDisagreementSpreadFallsOnTrainedInputsAndHasAnActionGradient) {
  torch::set_num_threads(1);
  const TransitionBatch seen = batch_of(64, 3, 1, 11);
  TransitionBatch unseen = batch_of(64, 3, 1, 12);
  unseen.obs = unseen.obs * 0.5 + 4.0;
  YAML::Node block = small_agent("sac-intrinsic", "rnd-disagreement");
  block["rnd_disagreement"]["learning_rate"] = 0.003;
  auto model = parse_bonus(block).make(3, 1, c10::Device(c10::kCPU), 3);
  trained_step(*model, seen);
  const double start = model->value(seen.obs, seen.action).mean().item<double>();
  for (int i = 0; i < 400; ++i) trained_step(*model, seen);
  const double seen_end = model->value(seen.obs, seen.action).mean().item<double>();
  const double unseen_end = model->value(unseen.obs, unseen.action).mean().item<double>();
  EXPECT_LT(seen_end, 0.5 * start);
  EXPECT_GT(unseen_end, 2.0 * seen_end);
  torch::Tensor action = seen.action.clone().requires_grad_(true);
  const torch::Tensor g =
      torch::autograd::grad({model->value(seen.obs, action).sum()}, {action})[0];
  EXPECT_GT(g.abs().sum().item<double>(), 0.0);
}

// Every bonus on every agent that takes one: it trains, writes its own train.csv columns, and a
// checkpoint taken mid-run resumes to the same next updates, bit for bit.
TEST(Bonuses, EveryBonusRunsOnEveryBonusAgentAndResumesBitForBit) {
  torch::set_num_threads(1);
  const c10::Device cpu(c10::kCPU);
  const TransitionBatch batch = batch_of(16, 3, 1, 13);
  std::vector<std::string> bonuses = builtin_bonuses();
  bonuses.push_back("squared-action");
  for (const std::string agent : {"maxinfosac", "sac-intrinsic", "eps-maxinfosac"})
    for (const std::string& bonus : bonuses) {
      SCOPED_TRACE(agent + " with " + bonus);
      const YAML::Node block = small_agent(agent, bonus);
      auto a = make_agent(block, 3, 1, cpu, 21);
      const std::vector<std::string> names = a->metric_names();
      EXPECT_NE(std::find(names.begin(), names.end(), find_bonus(bonus)->info.value_column),
                names.end());
      for (int i = 0; i < 3; ++i) a->update(batch, false);
      torch::serialize::OutputArchive out;
      a->save(out);
      std::stringstream s;
      out.save_to(s);
      torch::serialize::InputArchive in;
      in.load_from(s);
      auto b = make_agent(block, 3, 1, cpu, 99);  // another seed: everything must come from load
      b->load(in);
      for (int i = 0; i < 2; ++i) {
        const std::vector<double> x = a->update(batch, true), y = b->update(batch, true);
        ASSERT_EQ(x.size(), y.size());
        for (std::size_t k = 0; k < x.size(); ++k)
          if (!std::isnan(x[k])) {
            EXPECT_EQ(x[k], y[k]) << names[k];
          }
      }
      const Eigen::VectorXd obs = Eigen::VectorXd::Ones(3);
      EXPECT_EQ(a->act(obs, 10, 100), b->act(obs, 10, 100));
    }
}

// β's dual rule on any bonus: it moves β for a bonus that depends on the action, and leaves it
// exactly where it started for rnd, whose u is the same under π and π̄ (a zero dual gradient).
TEST(Bonuses, TheDualTemperatureMovesOnActionBonusesAndNotOnAStateBonus) {
  torch::set_num_threads(1);
  const TransitionBatch batch = batch_of(32, 3, 1, 14);
  for (const std::string bonus :
       {"information-gain", "disagreement", "rnd-disagreement", "squared-action", "rnd"}) {
    auto a = make_agent(small_agent("maxinfosac", bonus), 3, 1, c10::Device(c10::kCPU), 1);
    const std::vector<std::string> names = a->metric_names();
    const auto beta_at = std::find(names.begin(), names.end(), "beta") - names.begin();
    for (int i = 0; i < 30; ++i) a->update(batch, false);
    const double beta = a->update(batch, true)[static_cast<std::size_t>(beta_at)];
    if (bonus == "rnd") {
      EXPECT_EQ(beta, 1.0);
    } else {
      EXPECT_NE(beta, 1.0) << bonus;
    }
  }
}

// The test-only bonus is a full registry entry: listed, its key in the config's defaults (so
// --set reaches it), parsed through its schema, and its value reaches train.csv's column.
TEST(Bonuses, ABonusRegisteredFromOneFileIsListedConfiguredAndUsed) {
  ASSERT_NE(find_bonus("squared-action"), nullptr);
  const std::vector<BonusInfo> infos = bonus_infos();
  ASSERT_EQ(infos.size(), builtin_bonuses().size() + 1);
  for (std::size_t i = 0; i < builtin_bonuses().size(); ++i)
    EXPECT_EQ(infos[i].name, builtin_bonuses()[i]);
  EXPECT_EQ(infos.back().name, "squared-action");
  EXPECT_EQ(infos.back().keys, std::vector<std::string>{"squared_action"});
  core::Config cfg(deep_defaults());
  cfg.set("agent.bonus=squared-action");
  cfg.set("agent.squared_action.scale=0.5");
  cfg.set("agent.name=sac-intrinsic");
  cfg.set("agent.lambda=1");
  auto a = make_agent(cfg.node("agent"), 3, 2, c10::Device(c10::kCPU), 1);
  TransitionBatch batch = batch_of(8, 3, 2, 15);
  const std::vector<std::string> names = a->metric_names();
  const auto col = std::find(names.begin(), names.end(), "squared_action") - names.begin();
  const double u = a->update(batch, true)[col];
  EXPECT_GE(u, 0.0);
  EXPECT_LE(u, 0.5 * 2.0);  // c · |a|² with a in [-1, 1]²
  YAML::Node bad = small_agent("maxinfosac", "squared-action");
  bad["squared_action"]["scale"] = 0;
  EXPECT_EQ(refusal(bad),
            "config key 'agent.squared_action.scale': expected a number > 0, got '0'");
}

// Bad bonus settings exit 2 naming the key: an unknown name (with the Registry's suggestion), a
// bonus on an agent that takes none, a transition bonus asked to tune β, a bad aggregate.
TEST(Bonuses, BadBonusSettingsAreRefusedNamingTheKey) {
  YAML::Node typo = small_agent("maxinfosac", "rnd");
  typo["bonus"] = "rdn";
  EXPECT_EQ(refusal(typo),
            "config key 'agent.bonus': unknown bonus 'rdn'; did you mean 'rnd'? known: "
            "information-gain, disagreement, curiosity, rnd, rnd-disagreement, squared-action");
  YAML::Node sac = small_agent("sac", "rnd");
  EXPECT_EQ(refusal(sac),
            "config key 'agent.bonus': agent 'sac' takes no exploration bonus, got 'rnd'; the "
            "agents that take one: maxinfosac, eps-maxinfosac, sac-intrinsic, maxinforedq, "
            "maxinfodroq, maxinfooac");
  YAML::Node tuned = small_agent("maxinfosac", "curiosity");
  tuned["beta"]["tune"] = true;
  EXPECT_THAT(refusal(tuned),
              ::testing::StartsWith("config key 'agent.bonus': 'curiosity' is defined on stored "
                                    "transitions only, so maxinfosac cannot tune beta"));
  YAML::Node agg = small_agent("eps-maxinfosac", "disagreement");
  agg["disagreement"]["aggregate"] = "median";
  EXPECT_EQ(refusal(agg),
            "config key 'agent.disagreement.aggregate': expected mean, sum or max, got 'median'");
  YAML::Node members = small_agent("sac-intrinsic", "rnd-disagreement");
  members["rnd_disagreement"]["members"] = 1;
  EXPECT_THAT(refusal(members),
              ::testing::StartsWith("config key 'agent.rnd_disagreement.members': expected"));
  // sac with the default (null) bonus is fine.
  EXPECT_EQ(refusal(agent_defaults()), "(accepted)");
}

}  // namespace
}  // namespace maxinfo::deep
