// The agents and the trainer: the bonus reaches the critic target and the actor loss, ε-MaxInfo's
// explore decisions follow ε and are held for k steps, β is tuned while λ is not, a killed and
// resumed run reproduces the uninterrupted one, and SAC solves the gym pendulum.
#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/csv.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/core/statistics.hpp"
#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/agents/eps_maxinfosac.hpp"
#include "maxinfo/deep/agents/maxinfosac.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/agents/sac.hpp"
#include "maxinfo/deep/agents/sac_intrinsic.hpp"
#include "maxinfo/deep/train/trainer.hpp"

namespace maxinfo::deep {
namespace {

namespace fs = std::filesystem;

// A scratch folder removed at the end of the test.
struct Scratch {
  fs::path path;
  explicit Scratch(const std::string& name)
      : path(fs::temp_directory_path() /
             ("maxinfo-deep-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~Scratch() { fs::remove_all(path); }
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// A small, fast agent block (the shapes are what the tests need, not what learning needs).
YAML::Node tiny_agent(const std::string& name) {
  YAML::Node a = agent_defaults();
  a["name"] = name;
  a["hidden"] = YAML::Load("[32, 32]");
  a["ensemble"]["hidden"] = YAML::Load("[32, 32]");
  a["ensemble"]["members"] = 3;
  return a;
}

TransitionBatch random_batch(std::int64_t b, std::int64_t obs, std::int64_t act,
                             std::uint64_t seed) {
  torch::manual_seed(seed);
  return {torch::randn({b, obs}), torch::rand({b, act}) * 2 - 1, torch::randn({b}),
          torch::randn({b, obs}), torch::zeros({b})};
}

// A bonus of fixed value in the critic target and −k‖a − a0‖² in the actor loss.
class FixedBonus : public ExplorationBonus {
 public:
  FixedBonus(double target_value, double pull, double a0)
      : target_(target_value), pull_(pull), a0_(a0) {}
  torch::Tensor target_bonus(const torch::Tensor& next_obs, const torch::Tensor&) override {
    return torch::full({next_obs.size(0)}, target_);
  }
  torch::Tensor actor_bonus(const torch::Tensor&, const torch::Tensor& action) override {
    return -pull_ * (action - a0_).square().sum(-1);
  }

 private:
  double target_, pull_, a0_;
};

TEST(SacLearner, BonusEntersTheCriticTargetAsASoftValueTerm) {
  torch::set_num_threads(1);
  // r = 0, no termination, α ≈ 0, γ = 0.5 and τ = 1: Q = γ (Q + c) has the fixed point
  // γ c / (1 − γ) = c, so Q approaches 10 with the bonus and 0 without it.
  SacSettings s;
  s.hidden = {32, 32};
  s.learning_rate = 3e-3;
  s.gamma = 0.5;
  s.tau = 1.0;
  s.initial_alpha = 1e-8;
  s.tune_alpha = false;
  TransitionBatch batch = random_batch(64, 3, 1, 7);
  batch.reward = torch::zeros({64});
  for (const double c : {0.0, 10.0}) {
    SacLearner learner(3, 1, s, c10::Device(c10::kCPU), 11);
    FixedBonus bonus(c, 0.0, 0.0);
    SacStepStats stats;
    for (int i = 0; i < 1500; ++i) stats = learner.update(batch, &bonus);
    EXPECT_NEAR(stats.q_mean.item<double>(), c, 0.1 * c + 0.3) << "bonus " << c;
  }
}

TEST(SacLearner, ActorBonusGradientReachesThePolicyThroughTheAction) {
  torch::set_num_threads(1);
  SacSettings s;
  s.hidden = {32, 32};
  s.learning_rate = 3e-3;
  const TransitionBatch batch = random_batch(64, 3, 1, 8);
  auto mean_action = [&](double pull) {
    SacLearner learner(3, 1, s, c10::Device(c10::kCPU), 12);
    FixedBonus bonus(0.0, pull, 0.6);
    for (int i = 0; i < 400; ++i) learner.update(batch, &bonus);
    return learner.deterministic_action(batch.obs).mean().item<double>();
  };
  // A strong pull toward a0 = 0.6 moves the deterministic action there; without it, it does not.
  EXPECT_NEAR(mean_action(200.0), 0.6, 0.1);
  EXPECT_GT(std::abs(mean_action(0.0) - 0.6), 0.2);
}

std::vector<double> metrics_of(Agent& agent, const TransitionBatch& batch, const char* name) {
  const std::vector<std::string> names = agent.metric_names();
  const std::vector<double> m = agent.update(batch, true);
  const auto it = std::find(names.begin(), names.end(), name);
  EXPECT_NE(it, names.end()) << name;
  return {m[static_cast<std::size_t>(it - names.begin())]};
}

TEST(EpsMaxInfoSac, ExploresWithProbabilityEpsilonAndHoldsEachDecisionForKSteps) {
  torch::set_num_threads(1);
  const TransitionBatch batch = random_batch(16, 3, 1, 9);
  const Eigen::VectorXd obs = Eigen::VectorXd::Zero(3);
  {
    YAML::Node a = tiny_agent("eps-maxinfosac");
    a["epsilon"] = 0.3;
    a["hold_steps"] = 1;
    auto agent = make_agent(a, 3, 1, c10::Device(c10::kCPU), 5);
    for (int t = 1; t <= 3000; ++t) agent->act(obs, t, 3000);
    const double frac = metrics_of(*agent, batch, "explore_fraction")[0];
    EXPECT_NEAR(frac, 0.3, 0.03);  // binomial s.d. 0.008
  }
  {
    YAML::Node a = tiny_agent("eps-maxinfosac");
    a["epsilon"] = 0.5;
    a["hold_steps"] = 25;
    auto agent = make_agent(a, 3, 1, c10::Device(c10::kCPU), 6);
    int explored_blocks = 0;
    for (int block = 0; block < 40; ++block) {
      for (int i = 1; i <= 25; ++i) agent->act(obs, block * 25 + i, 1000);
      const double frac = metrics_of(*agent, batch, "explore_fraction")[0];
      EXPECT_TRUE(frac == 0.0 || frac == 1.0) << "block " << block << " mixed: " << frac;
      explored_blocks += frac == 1.0;
    }
    EXPECT_GT(explored_blocks, 8);
    EXPECT_LT(explored_blocks, 32);
  }
}

// Typed options make the agent the parsed block makes (the same updates, bit for bit), a changed
// option reaches it, and the registry refuses a taken name (the program's Error) and an unknown
// one (core::Registry's one wording, naming the config key).
TEST(AgentRegistry, TypedOptionsMakeTheParsedAgentAndNamesAreChecked) {
  torch::set_num_threads(1);
  const c10::Device cpu(c10::kCPU);
  const TransitionBatch batch = random_batch(32, 3, 1, 11);
  const SacIntrinsicOptions typed = parse_sac_intrinsic_options(tiny_agent("sac-intrinsic"));
  EXPECT_EQ(typed.bonus.info.name, "information-gain");  // agent.bonus: ~
  auto parsed = make_agent(tiny_agent("sac-intrinsic"), 3, 1, cpu, 4);
  auto built = agent_spec(typed).make(3, 1, cpu, 4, 1);
  SacIntrinsicOptions other = typed;
  other.lambda = 2.5;
  auto changed = agent_spec(other).make(3, 1, cpu, 4, 1);
  for (int i = 0; i < 5; ++i) {
    const std::vector<double> a = parsed->update(batch, true), b = built->update(batch, true);
    EXPECT_EQ(a, b) << "update " << i;
    EXPECT_EQ(metrics_of(*changed, batch, "lambda")[0], 2.5);
  }
  const auto no_maker = [](const YAML::Node&) { return AgentMaker(); };
  try {
    register_agent({.info = {.name = "sac", .description = "a second sac"}, .parse = no_maker});
    FAIL() << "a taken name was registered";
  } catch (const UsageError& e) {
    FAIL() << "a taken name is the program's mistake, not a UsageError: " << e.what();
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("'sac' is already registered"));
  }
  EXPECT_THROW(register_agent({.info = {.name = "no-parse"}}), Error);
  YAML::Node unknown = tiny_agent("sac");
  unknown["name"] = "maxinfosca";
  try {
    parse_agent(unknown);
    FAIL() << "an unknown agent was parsed";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "config key 'agent.name': unknown agent 'maxinfosca'; did you mean "
                 "'maxinfosac'? known: sac, maxinfosac, eps-maxinfosac, sac-intrinsic, redq, "
                 "maxinforedq, droq, maxinfodroq, oac, maxinfooac");
  }
  EXPECT_EQ(agent_infos().size(), 10u);  // this binary registers none of its own
  // An agent without keys of its own (null defaults) registers, and is made through its entry.
  EXPECT_TRUE(register_agent({.info = {.name = "sac-again", .description = "sac, renamed"},
                              .parse = [](const YAML::Node& agent) {
                                return agent_spec(parse_sac_settings(agent)).make;
                              }}));
  YAML::Node again = tiny_agent("sac");
  again["name"] = "sac-again";
  EXPECT_EQ(parse_agent(again).make(3, 1, cpu, 4, 1)->name(), "sac");
  EXPECT_EQ(agent_defaults().size(), tiny_agent("sac").size());  // no key was added
}

void expect_sac_settings_eq(const SacSettings& a, const SacSettings& b) {
  EXPECT_EQ(a.hidden, b.hidden);
  EXPECT_EQ(a.learning_rate, b.learning_rate);
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(a.tau, b.tau);
  EXPECT_EQ(a.initial_alpha, b.initial_alpha);
  EXPECT_EQ(a.tune_alpha, b.tune_alpha);
  EXPECT_EQ(a.target_entropy_auto, b.target_entropy_auto);
}

void expect_ensemble_eq(const EnsembleOptions& a, const EnsembleOptions& b = {}) {
  EXPECT_EQ(a.members, b.members);
  EXPECT_EQ(a.hidden, b.hidden);
  EXPECT_EQ(a.learning_rate, b.learning_rate);
  EXPECT_EQ(a.noise_std, b.noise_std);
}

// Each agent's options struct is the one visible statement of its defaults: parsing the
// config's default agent block gives the struct's defaults, and each entry lists its own keys.
TEST(AgentRegistry, EachAgentsStructDefaultsAreItsConfigDefaults) {
  const YAML::Node defaults = agent_defaults();
  EXPECT_EQ(defaults["name"].as<std::string>(), "maxinfosac");
  expect_sac_settings_eq(parse_sac_settings(defaults), SacSettings{});

  const MaxInfoSacOptions m = parse_maxinfosac_options(defaults), m0;
  expect_sac_settings_eq(m.sac, m0.sac);
  EXPECT_EQ(m.bonus.info.name, m0.bonus.info.name);
  expect_ensemble_eq(ensemble_options().parse(defaults, "agent"));
  EXPECT_EQ(m.beta_initial, m0.beta_initial);
  EXPECT_EQ(m.tune_beta, m0.tune_beta);
  EXPECT_EQ(m.beta_learning_rate, m0.beta_learning_rate);

  const EpsMaxInfoSacOptions e = parse_eps_maxinfosac_options(defaults), e0;
  expect_sac_settings_eq(e.sac, e0.sac);
  EXPECT_EQ(e.bonus.info.name, e0.bonus.info.name);
  EXPECT_EQ(YAML::Dump(e.epsilon->to_yaml()), YAML::Dump(e0.epsilon->to_yaml()));
  EXPECT_EQ(e.hold_steps, e0.hold_steps);

  const SacIntrinsicOptions i = parse_sac_intrinsic_options(defaults), i0;
  expect_sac_settings_eq(i.sac, i0.sac);
  EXPECT_EQ(i.bonus.info.name, i0.bonus.info.name);
  EXPECT_EQ(i.lambda, i0.lambda);

  const std::vector<std::string> sac_keys = {"hidden", "learning_rate", "gamma",
                                             "tau",    "alpha",         "target_entropy"};
  auto keys = [&](std::vector<std::string> own) {
    std::vector<std::string> k = sac_keys;
    k.insert(k.end(), own.begin(), own.end());
    return k;
  };
  EXPECT_EQ(find_agent("sac")->info.keys, sac_keys);
  EXPECT_EQ(find_agent("maxinfosac")->info.keys, keys({"beta"}));
  EXPECT_EQ(find_agent("eps-maxinfosac")->info.keys, keys({"epsilon", "hold_steps"}));
  EXPECT_EQ(find_agent("sac-intrinsic")->info.keys, keys({"lambda"}));
  // agent_infos() adds the bonuses' keys to the agents that take one.
  const std::vector<std::string> bonus_keys = core::top_level_keys(bonus_options());
  EXPECT_EQ(std::vector<std::string>(bonus_keys.begin(), bonus_keys.begin() + 6),
            (std::vector<std::string>{"bonus", "ensemble", "disagreement", "curiosity", "rnd",
                                      "rnd_disagreement"}));
  for (const AgentInfo& a : agent_infos()) {
    std::vector<std::string> expected = {"updates_per_step"};  // every agent's
    const std::vector<std::string>& own = find_agent(a.name)->info.keys;
    expected.insert(expected.end(), own.begin(), own.end());
    if (find_agent(a.name)->takes_bonus)
      expected.insert(expected.end(), bonus_keys.begin(), bonus_keys.end());
    EXPECT_EQ(a.keys, expected) << a.name;
  }
}

// The dotted leaf keys of a defaults map ("alpha.initial"; a schedule node is one leaf).
void leaf_keys(const YAML::Node& map, const std::string& prefix, std::vector<std::string>& out) {
  for (const auto& kv : map) {
    const std::string key = prefix + kv.first.Scalar();
    if (kv.second.IsMap() && kv.second.Tag() != "!open")
      leaf_keys(kv.second, key + ".", out);
    else
      out.push_back(key);
  }
}

// One declaration: the docs rows (maxinfo list keys deep, list agents) are exactly the keys of
// the config's defaults, in its order, and the run's keys parse to RunSettings' own defaults
// where the struct's are the config's (buffer_size is capped at steps; the repeat resolved).
TEST(RunOptions, TheDocRowsAreTheDefaultsKeysAndParseToTheStructsDefaults) {
  std::vector<std::string> from_defaults, from_docs;
  leaf_keys(deep_defaults(), "", from_defaults);
  for (const core::OptionDoc& d : deep_run_keys()) from_docs.push_back(d.key);
  for (const core::OptionDoc& d : agent_options()) from_docs.push_back("agent." + d.key);
  EXPECT_EQ(from_defaults, from_docs);

  const RunSettings s = run_options().parse(deep_defaults(), ""), s0;
  EXPECT_EQ(s.seed, s0.seed);
  EXPECT_EQ(s.device, s0.device);
  EXPECT_EQ(s.env_name, s0.env_name);
  EXPECT_EQ(s.env_model, s0.env_model);
  EXPECT_EQ(s.action_repeat, 2);  // 0 = pendulum-swingup's own
  EXPECT_EQ(s.action_cost, s0.action_cost);
  EXPECT_EQ(s.steps, s0.steps);
  EXPECT_EQ(s.batch_size, s0.batch_size);
  EXPECT_EQ(s.buffer_size, s0.steps);  // 1000000 capped at steps
  EXPECT_EQ(s.random_steps, s0.random_steps);
  EXPECT_EQ(s.eval_every, s0.eval_every);
  EXPECT_EQ(s.eval_episodes, s0.eval_episodes);
  EXPECT_EQ(s.log_every, s0.log_every);
  EXPECT_EQ(s.checkpoint_every, s0.checkpoint_every);

  YAML::Node bad = deep_defaults();
  bad["eval"]["episodes"] = "2.5";
  try {
    run_options().parse(bad, "");
    FAIL() << "eval.episodes = 2.5 was read";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "config key 'eval.episodes': expected a positive integer, got '2.5'");
  }
}

TEST(WeightedBonus, BetaIsTunedInMaxInfoSacAndLambdaStaysFixed) {
  torch::set_num_threads(1);
  const TransitionBatch batch = random_batch(32, 3, 1, 10);
  auto maxinfo = make_agent(tiny_agent("maxinfosac"), 3, 1, c10::Device(c10::kCPU), 1);
  auto fixed = make_agent(tiny_agent("sac-intrinsic"), 3, 1, c10::Device(c10::kCPU), 1);
  double beta = 1.0, lambda = 1.0;
  for (int i = 0; i < 50; ++i) {
    beta = metrics_of(*maxinfo, batch, "beta")[0];
    lambda = metrics_of(*fixed, batch, "lambda")[0];
  }
  EXPECT_NE(beta, 1.0);
  EXPECT_GT(beta, 0.9);  // 50 Adam steps of 3e-4 on log β move it by at most e^±0.015
  EXPECT_LT(beta, 1.1);
  EXPECT_EQ(lambda, 1.0);
}

// A small pendulum run for the trainer tests; "NAME@G" runs NAME with updates_per_step G.
core::Config small_run(const std::string& agent_at, std::int64_t steps) {
  const std::string agent = agent_at.substr(0, agent_at.find('@'));
  core::Config cfg(deep_defaults());
  cfg.set("env.name=pendulum");
  cfg.set("steps=" + std::to_string(steps));
  cfg.set("batch_size=32");
  cfg.set("eval.every=250");
  cfg.set("eval.episodes=2");
  cfg.set("checkpoint_every=300");
  cfg.set("log_every=100");
  YAML::Node a = tiny_agent(agent);
  if (agent == "eps-maxinfosac") a["hold_steps"] = 7;
  if (agent != agent_at) a["updates_per_step"] = std::stoi(agent_at.substr(agent.size() + 1));
  YAML::Node over;
  over["agent"] = a;
  cfg.merge_node(over, "test");
  return cfg;
}

// train.csv without its timing column (steps_per_second differs between runs by nature).
std::string train_log_without_timing(const fs::path& dir) {
  const core::CsvTable t = core::read_csv(dir / "train.csv");
  const std::size_t sps = t.column("steps_per_second");
  std::string out;
  for (const auto& row : t.rows)
    for (std::size_t i = 0; i < row.size(); ++i)
      if (i != sps) out += row[i] + (i + 1 == row.size() ? "\n" : ",");
  return out;
}

class ResumeTest : public ::testing::TestWithParam<std::string> {};

TEST_P(ResumeTest, AKilledAndResumedRunReproducesTheUninterruptedOne) {
  torch::set_num_threads(1);
  const core::Config cfg = small_run(GetParam(), 1000);
  Scratch a("resume-a-" + GetParam()), b("resume-b-" + GetParam());
  TrainHooks quiet;
  quiet.quiet = true;
  const TrainSummary whole = train(parse_run_settings(cfg), a.path, false, quiet);
  ASSERT_EQ(whole.steps_done, 1000);

  // Killed at step 700: the last checkpoint is the one at the end of the episode at step 600.
  TrainHooks kill = quiet;
  kill.keep_going = [](std::int64_t t) { return t < 700; };
  const TrainSummary first = train(parse_run_settings(cfg), b.path, false, kill);
  ASSERT_EQ(first.steps_done, 700);
  ASSERT_TRUE(fs::exists(b.path / "checkpoint.pt"));
  const TrainSummary rest = train(parse_run_settings(cfg), b.path, true, quiet);
  EXPECT_EQ(rest.steps_done, 1000);
  // The resumed part evaluated at 750 and 1000 again; the returns equal the whole run's.
  ASSERT_GE(rest.evals.size(), 2u);
  EXPECT_EQ(rest.evals.front().step, 750);
  EXPECT_EQ(rest.evals.front().returns, whole.evals[2].returns);
  for (const char* f : {"eval.csv", "episodes.csv", "states.csv"})
    EXPECT_EQ(slurp(a.path / f), slurp(b.path / f)) << f;
  EXPECT_EQ(train_log_without_timing(a.path), train_log_without_timing(b.path));
  // train.csv counts the updates: updates_per_step per agent step, across the resume too.
  const core::CsvTable log = core::read_csv(b.path / "train.csv");
  const std::int64_t utd = parse_run_settings(cfg).agent.updates_per_step;
  ASSERT_FALSE(log.rows.empty());
  for (const auto& row : log.rows)
    EXPECT_EQ(std::stoll(row[log.column("updates")]), utd * std::stoll(row[log.column("step")]));
}

// An agent that only counts its update() calls (and the distinct batches they get).
class UpdateCounter : public Agent {
 public:
  explicit UpdateCounter(std::shared_ptr<std::int64_t> calls) : calls_(std::move(calls)) {}
  std::string name() const override { return "update-counter"; }
  Eigen::VectorXd act(const Eigen::VectorXd&, std::int64_t, std::int64_t) override {
    return Eigen::VectorXd::Zero(1);
  }
  Eigen::VectorXd evaluate(const Eigen::VectorXd&) override { return Eigen::VectorXd::Zero(1); }
  std::vector<double> update(const TransitionBatch&, bool want_metrics) override {
    ++*calls_;
    if (!want_metrics) return {};
    return {static_cast<double>(*calls_)};
  }
  std::vector<std::string> metric_names() const override { return {"calls"}; }
  void save(torch::serialize::OutputArchive&) const override {}
  void load(torch::serialize::InputArchive&) override {}

 private:
  std::shared_ptr<std::int64_t> calls_;
};

// updates_per_step G makes the loop call update() G times per agent step (not only count them),
// and the logged metrics are the last call's.
TEST(Trainer, UpdatesPerStepCallsTheAgentsUpdateThatManyTimesPerStep) {
  for (const std::int64_t g : {1, 3}) {
    RunSettings s = parse_run_settings(small_run("sac", 200));
    auto calls = std::make_shared<std::int64_t>(0);
    s.agent = {"update-counter",
               [calls](std::int64_t, std::int64_t, c10::Device, std::uint64_t, int) {
                 return std::make_unique<UpdateCounter>(calls);
               },
               g};
    s.identity.clear();
    Scratch dir("utd-" + std::to_string(g));
    TrainHooks quiet;
    quiet.quiet = true;
    ASSERT_EQ(train(s, dir.path, false, quiet).steps_done, 200);
    EXPECT_EQ(*calls, 200 * g);
    const core::CsvTable log = core::read_csv(dir.path / "train.csv");
    ASSERT_EQ(log.rows.size(), 2u);  // log_every 100
    EXPECT_EQ(log.rows[1][log.column("updates")], std::to_string(200 * g));
    EXPECT_EQ(std::stod(log.rows[1][log.column("calls")]), 200.0 * static_cast<double>(g));
  }
}

TEST(Trainer, NonFiniteLossesStopTheRunAndLeaveTheLastCheckpointIntact) {
  torch::set_num_threads(1);
  const core::Config cfg = small_run("sac", 1000);
  Scratch dir("nonfinite");
  TrainHooks kill;
  kill.quiet = true;
  kill.keep_going = [](std::int64_t t) { return t < 450; };
  train(parse_run_settings(cfg), dir.path, false, kill);
  const std::string before = slurp(dir.path / "checkpoint.pt");
  ASSERT_FALSE(before.empty());
  // The same folder trained afresh with an action cost of 1e30 per unit action (a resume must
  // keep the config, so the poison comes with a fresh start over the old checkpoint): rewards
  // stay finite in float32, the squared TD errors overflow, so the run must stop before it
  // replaces the checkpoint.
  core::Config poisoned = cfg;
  poisoned.set("env.action_cost=1e30");
  poisoned.set("log_every=100000");  // only the pre-checkpoint check can catch it in time
  TrainHooks quiet;
  quiet.quiet = true;
  try {
    train(parse_run_settings(poisoned), dir.path, false, quiet);
    FAIL() << "a run with non-finite losses finished";
  } catch (const Error& e) {
    EXPECT_THAT(std::string(e.what()), ::testing::HasSubstr("not finite"));
  }
  EXPECT_EQ(slurp(dir.path / "checkpoint.pt"), before);
}

INSTANTIATE_TEST_SUITE_P(Agents, ResumeTest,
                         ::testing::Values("sac", "maxinfosac", "eps-maxinfosac", "sac-intrinsic",
                                           "maxinfosac@3", "redq@2", "maxinforedq@2", "droq@2",
                                           "maxinfodroq@2", "oac", "maxinfooac"),
                         [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           std::replace(n.begin(), n.end(), '@', '_');
                           return n;
                         });

TEST(Trainer, ResultsDoNotDependOnTheThreadCount) {
  for (const std::string agent : {"maxinfosac", "eps-maxinfosac", "sac-intrinsic"}) {
    const core::Config cfg = small_run(agent, 500);
    Scratch one("threads-1-" + agent), two("threads-2-" + agent);
    TrainHooks quiet;
    quiet.quiet = true;
    // One thread everywhere, against two libtorch threads and the agent's independent work on two
    // threads (ε-MaxInfoSAC's two learners; the ensemble's gradient beside the SAC step).
    torch::set_num_threads(1);
    train(parse_run_settings(cfg), one.path, false, quiet);
    torch::set_num_threads(2);
    TrainHooks two_threads = quiet;
    two_threads.threads = 2;
    train(parse_run_settings(cfg), two.path, false, two_threads);
    torch::set_num_threads(1);
    EXPECT_EQ(slurp(one.path / "eval.csv"), slurp(two.path / "eval.csv")) << agent;
    EXPECT_EQ(train_log_without_timing(one.path), train_log_without_timing(two.path)) << agent;
  }
}

// SAC with the official defaults on the gym pendulum: mean evaluation return >= -300 within 20k
// steps (it gets there in a few thousand); a learning rate too small to learn does not, which
// shows the check can fail.
double best_pendulum_return(double learning_rate, std::int64_t steps) {
  torch::set_num_threads(1);
  core::Config cfg(deep_defaults());
  cfg.set("env.name=pendulum");
  cfg.set("agent.name=sac");
  cfg.set("agent.learning_rate=" + core::format_double(learning_rate));
  cfg.set("steps=" + std::to_string(steps));
  cfg.set("eval.every=1000");
  cfg.set("checkpoint_every=100000");
  Scratch dir("pendulum-" + std::to_string(steps));
  double best = -1e9;
  TrainHooks hooks;
  hooks.quiet = true;
  hooks.after_eval = [&](const EvalResult& r) {
    best = std::max(best, core::mean(r.returns));
    return best < -300.0;  // stop once the target is reached
  };
  train(parse_run_settings(cfg), dir.path, false, hooks);
  return best;
}

TEST(Trainer, SacReachesMinus300OnGymPendulumWithin20kSteps) {
  EXPECT_GE(best_pendulum_return(3e-4, 20000), -300.0);
}

TEST(Trainer, SacWithAVanishingLearningRateDoesNotSolvePendulum) {
  EXPECT_LT(best_pendulum_return(1e-7, 3000), -300.0);
}

}  // namespace
}  // namespace maxinfo::deep
