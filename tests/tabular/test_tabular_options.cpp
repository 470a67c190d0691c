// The tabular agents' and environments' option schemas (tabular::*_options, env_options): the
// declared defaults parse to the options structs' own initial values, each entry's doc rows are
// its schema's, and a bad value is refused naming its full key.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <functional>
#include <string>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/tabular/agents.hpp"
#include "maxinfo/tabular/environments.hpp"

namespace maxinfo::tabular {
namespace {

using ::testing::HasSubstr;

std::string usage_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no UsageError)";
}

// A schedule as its YAML text, so two schedules compare by what they are.
std::string text_of(const std::shared_ptr<const core::Schedule>& s) {
  YAML::Emitter e;
  e << s->to_yaml();
  return e.c_str();
}

template <class T>
T parse_defaults(const core::OptionSchema<T>& schema) {
  return schema.parse(schema.defaults(), "agent.x");
}

void expect_model_defaults(const ModelOptions& got) {
  const ModelOptions want;
  EXPECT_EQ(got.prior, want.prior);
  EXPECT_EQ(got.reward_kappa, want.reward_kappa);
  EXPECT_EQ(got.reward_noise, want.reward_noise);
  EXPECT_EQ(got.plan_tolerance, want.plan_tolerance);
  EXPECT_EQ(got.plan_max_sweeps, want.plan_max_sweeps);
}

// Parsed from a start whose every value differs from the defaults, so a default that only
// "agrees" because the read never happened fails too.
TEST(TabularOptions, DeclaredDefaultsParseToTheOptionsStructsOwnValues) {
  ModelOptions odd_model;
  odd_model.prior = 7;
  odd_model.reward_kappa = 7;
  odd_model.reward_noise = 7;
  odd_model.plan_tolerance = 0.7;
  odd_model.plan_max_sweeps = 7;
  expect_model_defaults(model_options().parse(model_options().defaults(), "m", odd_model));
  {
    QLearningOptions odd;
    odd.epsilon = core::constant_schedule(0.7);
    odd.learning_rate = 0.7;
    odd.initial_q = 7;
    const QLearningOptions got = q_learning_options().parse(q_learning_options().defaults(),
                                                            "agent.q-learning", odd),
                           want;
    EXPECT_EQ(text_of(got.epsilon), text_of(want.epsilon));
    EXPECT_EQ(got.learning_rate, want.learning_rate);
    EXPECT_EQ(got.initial_q, want.initial_q);
  }
  {
    const SoftQOptions got = parse_defaults(soft_q_options()), want;
    EXPECT_EQ(text_of(got.alpha), text_of(want.alpha));
    EXPECT_EQ(got.learning_rate, want.learning_rate);
  }
  {
    MaxInfoSoftOptions odd;
    odd.alpha = 7;
    odd.beta = core::constant_schedule(7);
    odd.beta_auto = true;
    odd.polyak = 0.7;
    odd.model = odd_model;
    const MaxInfoSoftOptions got = maxinfo_soft_options().parse(maxinfo_soft_options().defaults(),
                                                                "agent.maxinfo-soft", odd),
                             want;
    EXPECT_EQ(got.alpha, want.alpha);
    EXPECT_EQ(text_of(got.beta), text_of(want.beta));
    EXPECT_EQ(got.beta_auto, want.beta_auto);
    EXPECT_EQ(got.polyak, want.polyak);
    expect_model_defaults(got.model);
    // beta_initial and beta_learning_rate are read only with beta_auto: true
    YAML::Node tuned = maxinfo_soft_options().defaults();
    tuned["beta_auto"] = true;
    const MaxInfoSoftOptions t = maxinfo_soft_options().parse(tuned, "agent.maxinfo-soft");
    EXPECT_EQ(t.beta_initial, want.beta_initial);
    EXPECT_EQ(t.beta_learning_rate, want.beta_learning_rate);
  }
  {
    const EpsMaxInfoOptions got = parse_defaults(eps_maxinfo_options()), want;
    EXPECT_EQ(got.alpha, want.alpha);
    EXPECT_EQ(text_of(got.epsilon), text_of(want.epsilon));
    EXPECT_EQ(got.hold, want.hold);
    expect_model_defaults(got.model);
  }
  expect_model_defaults(parse_defaults(psrl_options()).model);
  {
    const UcbviOptions got = parse_defaults(ucbvi_options()), want;
    EXPECT_EQ(got.bonus_scale, want.bonus_scale);
    EXPECT_EQ(got.delta, want.delta);
    expect_model_defaults(got.model);
  }
}

// Each built-in entry's options are its schema's doc rows, and agent_defaults() is made of them.
TEST(TabularOptions, EntriesCarryTheirSchemasRowsAndTheDefaultsComeFromThem) {
  const std::vector<std::pair<std::string, std::vector<core::OptionDoc>>> schemas = {
      {"q-learning", q_learning_options().docs()},
      {"soft-q", soft_q_options().docs()},
      {"maxinfo-soft", maxinfo_soft_options().docs()},
      {"eps-maxinfo", eps_maxinfo_options().docs()},
      {"psrl", psrl_options().docs()},
      {"ucbvi", ucbvi_options().docs()}};
  const std::vector<AgentInfo> agents = list_agents();
  ASSERT_GE(agents.size(), schemas.size());
  const YAML::Node defaults = agent_defaults();
  for (std::size_t i = 0; i < schemas.size(); ++i) {
    const auto& [name, docs] = schemas[i];
    ASSERT_EQ(agents[i].name, name);
    ASSERT_EQ(agents[i].options.size(), docs.size()) << name;
    std::size_t k = 0;
    for (const auto& kv : defaults[name]) {
      ASSERT_LT(k, docs.size()) << name;
      EXPECT_EQ(agents[i].options[k].key, docs[k].key) << name;
      EXPECT_EQ(agents[i].options[k].default_yaml, docs[k].default_yaml) << name;
      EXPECT_EQ(kv.first.Scalar(), docs[k].key) << name;
      EXPECT_FALSE(docs[k].doc.empty()) << name << "." << docs[k].key;
      EXPECT_FALSE(docs[k].accepts.empty()) << name << "." << docs[k].key;
      ++k;
    }
    EXPECT_EQ(k, docs.size()) << name;
  }
}

// Every option of every built-in agent refuses a value that is no value of it (a word where a
// number or schedule goes, a map where a number goes), naming agent.NAME.KEY in full.
TEST(TabularOptions, ABadValueIsRefusedNamingTheFullKey) {
  const YAML::Node defaults = agent_defaults();
  for (const AgentInfo& a : list_agents()) {
    if (!defaults[a.name].IsDefined() || a.options.empty()) continue;
    for (const core::OptionDoc& d : a.options) {
      YAML::Node params = YAML::Clone(defaults[a.name]);
      if (a.name == "maxinfo-soft") params["beta_auto"] = true;  // so the tuner's keys are read
      params[d.key] = YAML::Load("[1, 2]");
      const std::string e = usage_error_of([&] { parse_agent(a.name, params); });
      EXPECT_THAT(e, HasSubstr("config key 'agent." + a.name + "." + d.key + "'"))
          << a.name << "." << d.key;
    }
  }
  // 2.5 for an integer is refused, never truncated
  YAML::Node eps = YAML::Clone(defaults["eps-maxinfo"]);
  eps["hold"] = 2.5;
  EXPECT_EQ(usage_error_of([&] { parse_agent("eps-maxinfo", eps); }),
            "config key 'agent.eps-maxinfo.hold': expected an integer in [1, 1000000000000], got "
            "'2.5'");
  // without beta_auto the tuner's keys are not read
  YAML::Node soft = YAML::Clone(defaults["maxinfo-soft"]);
  soft["beta_initial"] = -1;
  EXPECT_EQ(usage_error_of([&] { parse_agent("maxinfo-soft", soft); }), "(no UsageError)");
  soft["beta_auto"] = true;
  EXPECT_EQ(usage_error_of([&] { parse_agent("maxinfo-soft", soft); }),
            "config key 'agent.maxinfo-soft.beta_initial': expected beta_initial > 0, got '-1'");
}

// The env.* declaration: its defaults build the same environment as EnvParams' own values (0 or
// a negative probability: the env's default), its keys are EnvParams' in order, and a bad value
// is refused naming env.KEY.
TEST(TabularOptions, EnvKeysParseToTheEnvsDefaultsAndRefuseBadValuesByKey) {
  const YAML::Node defaults = env_options().defaults();
  std::vector<std::string> keys;
  for (const auto& kv : defaults) keys.push_back(kv.first.Scalar());
  EXPECT_EQ(keys,
            (std::vector<std::string>{"name", "size", "actions", "branching", "fail_prob", "slip",
                                      "mapping_seed", "randomize_actions", "seed", "horizon"}));
  EnvParams odd;
  odd.size = odd.actions = odd.branching = odd.horizon = 9;
  odd.mapping_seed = odd.seed = 9;
  odd.randomize_actions = false;
  const EnvParams parsed = env_options().parse(defaults, "env", odd);
  const EnvParams plain;
  EXPECT_EQ(parsed.name, plain.name);
  EXPECT_EQ(parsed.size, 0);
  EXPECT_EQ(parsed.actions, 0);
  EXPECT_EQ(parsed.branching, 0);
  EXPECT_EQ(parsed.horizon, 0);
  EXPECT_EQ(parsed.mapping_seed, plain.mapping_seed);
  EXPECT_EQ(parsed.seed, plain.seed);
  EXPECT_EQ(parsed.randomize_actions, plain.randomize_actions);
  for (const char* name :
       {"riverswim", "riverswim-sl", "deepsea", "chain", "garnet", "gridworld"}) {
    EnvParams a = parsed, b = plain;
    a.name = b.name = name;
    const Environment ea = make_environment(a), eb = make_environment(b);
    EXPECT_EQ(ea.description, eb.description) << name;
    EXPECT_EQ(ea.horizon, eb.horizon) << name;
    EXPECT_EQ(ea.mdp.probability, eb.mdp.probability) << name;
  }
  const auto refusal = [&](const char* key, const char* value) {
    YAML::Node env = YAML::Clone(defaults);
    env[key] = YAML::Load(value);
    return usage_error_of([&] { env_options().parse(env, "env"); });
  };
  EXPECT_EQ(refusal("size", "2.5"),
            "config key 'env.size': expected a positive integer (or ~ for the env's default), got "
            "'2.5'");
  EXPECT_EQ(refusal("horizon", "0"),
            "config key 'env.horizon': expected a positive integer (or ~ for the env's default), "
            "got '0'");
  EXPECT_EQ(refusal("fail_prob", "2"),
            "config key 'env.fail_prob': expected 0 <= fail_prob <= 1, got '2'");
  EXPECT_EQ(refusal("slip", "1.5"), "config key 'env.slip': expected 0 <= slip <= 1, got '1.5'");
  EXPECT_THAT(refusal("mapping_seed", "-1"), HasSubstr("config key 'env.mapping_seed': expected"));
  EXPECT_THAT(refusal("randomize_actions", "maybe"),
              HasSubstr("config key 'env.randomize_actions': expected true or false"));
  EXPECT_THAT(refusal("name", "[a]"), HasSubstr("config key 'env.name': expected a string"));
}

}  // namespace
}  // namespace maxinfo::tabular
