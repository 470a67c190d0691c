#include "core/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <functional>

#include "core/error.hpp"

namespace {

using maxinfo::UsageError;
using maxinfo::core::Config;
using ::testing::HasSubstr;

YAML::Node defaults() {
  return YAML::Load(R"(
seed: 1
name: run
verbose: false
gp:
  noise: 0.1
  kernel:
    type: rbf
    lengthscale: 0.2
  restarts: 3
policy:
  schedule: ~
arms: [0.1, 0.5]
policies: [greedy, eps-greedy]
horizon: 1000
)");
}

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("maxinfo_test_config_" + std::to_string(::getpid()) + "_" + name);
  std::ofstream(path) << text;
  return path;
}

std::string usage_error(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "";
}

TEST(Config, DefaultsAreReadable) {
  const Config c(defaults());
  EXPECT_EQ(c.get<std::uint64_t>("seed"), 1u);
  EXPECT_EQ(c.get<std::string>("name"), "run");
  EXPECT_FALSE(c.get<bool>("verbose"));
  EXPECT_DOUBLE_EQ(c.get<double>("gp.noise"), 0.1);
  EXPECT_EQ(c.get<int>("gp.restarts"), 3);
  EXPECT_EQ(c.get<std::int64_t>("horizon"), 1000);
  EXPECT_EQ(c.get<std::vector<double>>("arms"), (std::vector<double>{0.1, 0.5}));
  EXPECT_EQ(c.get<std::vector<std::string>>("policies"),
            (std::vector<std::string>{"greedy", "eps-greedy"}));
  EXPECT_TRUE(c.node("policy.schedule").IsNull());
}

TEST(Config, DefaultsAreNotAliased) {
  YAML::Node d = defaults();
  Config c(d);
  c.set("gp.noise=0.5");
  EXPECT_EQ(d["gp"]["noise"].as<double>(), 0.1);
  d["gp"]["noise"] = 9;
  EXPECT_DOUBLE_EQ(c.get<double>("gp.noise"), 0.5);
  YAML::Node copy = c.node("gp");
  copy["noise"] = 7;
  EXPECT_DOUBLE_EQ(c.get<double>("gp.noise"), 0.5);
}

TEST(Config, MergeFileOverridesNestedKeysOnly) {
  Config c(defaults());
  const auto path = write_file("a.yaml", "gp:\n  kernel:\n    lengthscale: 0.7\nseed: 5\n");
  c.merge_file(path.string());
  std::filesystem::remove(path);
  EXPECT_DOUBLE_EQ(c.get<double>("gp.kernel.lengthscale"), 0.7);
  EXPECT_EQ(c.get<std::string>("gp.kernel.type"), "rbf");  // untouched sibling
  EXPECT_DOUBLE_EQ(c.get<double>("gp.noise"), 0.1);
  EXPECT_EQ(c.get<int>("seed"), 5);
}

TEST(Config, SetNestedAndFlowValues) {
  Config c(defaults());
  c.set("gp.kernel.lengthscale=0.05");
  c.set("arms=[1, 2, 3.5]");
  c.set("policy.schedule={type: power, alpha: 0.5}");
  c.set("policy.schedule.c=2");  // edits inside the open node
  c.set("gp={noise: 0.3}");      // a map merges key by key
  c.set("name=hello world");
  EXPECT_DOUBLE_EQ(c.get<double>("gp.kernel.lengthscale"), 0.05);
  EXPECT_EQ(c.get<std::vector<double>>("arms"), (std::vector<double>{1, 2, 3.5}));
  EXPECT_EQ(c.get<std::string>("policy.schedule.type"), "power");
  EXPECT_DOUBLE_EQ(c.get<double>("policy.schedule.alpha"), 0.5);
  EXPECT_DOUBLE_EQ(c.get<double>("policy.schedule.c"), 2.0);
  EXPECT_DOUBLE_EQ(c.get<double>("gp.noise"), 0.3);
  EXPECT_EQ(c.get<int>("gp.restarts"), 3);
  EXPECT_EQ(c.get<std::string>("name"), "hello world");
  c.set("policy.schedule=0.1");  // open nodes are replaced wholesale
  EXPECT_DOUBLE_EQ(c.get<double>("policy.schedule"), 0.1);
}

TEST(Config, UnknownKeysNameTheDottedKeyFileAndAllowedKeys) {
  Config c(defaults());
  const auto path = write_file("b.yaml", "gp:\n  kernel:\n    lengthscal: 0.7\n");
  const std::string msg = usage_error([&] { c.merge_file(path.string()); });
  std::filesystem::remove(path);
  EXPECT_THAT(msg, HasSubstr("'gp.kernel.lengthscal'"));
  EXPECT_THAT(msg, HasSubstr(path.string()));
  EXPECT_THAT(msg, HasSubstr("type, lengthscale"));
  EXPECT_THAT(usage_error([&] { c.set("gp.nosie=1"); }), HasSubstr("'gp.nosie'"));
  EXPECT_THAT(usage_error([&] { c.set("gp.nosie=1"); }), HasSubstr("noise, kernel, restarts"));
  EXPECT_THAT(usage_error([&] { c.set("top=1"); }), HasSubstr("'top'"));
  EXPECT_THAT(usage_error([&] { c.set("gp.noise.x=1"); }), HasSubstr("gp.noise"));
  EXPECT_THAT(usage_error([&] { c.set("gp.noise"); }), HasSubstr("KEY=VALUE"));
  EXPECT_THAT(usage_error([&] { c.set("gp=3"); }), HasSubstr("expected a map"));
  EXPECT_THAT(usage_error([&] { c.set("gp.noise=[1]"); }), HasSubstr("expected a single value"));
  EXPECT_THAT(usage_error([&] { c.get<double>("gp.missing"); }), HasSubstr("'gp.missing'"));
}

TEST(Config, InvalidYamlAndMissingFile) {
  Config c(defaults());
  const auto path = write_file("c.yaml", "seed: 1\ngp: [unclosed\n");
  const std::string msg = usage_error([&] { c.merge_file(path.string()); });
  std::filesystem::remove(path);
  EXPECT_THAT(msg, HasSubstr(path.string()));
  EXPECT_THAT(msg, HasSubstr("line "));
  EXPECT_THAT(usage_error([&] { c.merge_file("/nonexistent/x.yaml"); }),
              HasSubstr("/nonexistent/x.yaml"));
}

TEST(Config, WrongTypesNameKeyAndValue) {
  Config c(defaults());
  c.set("gp.noise=abc");
  EXPECT_THAT(usage_error([&] { c.get<double>("gp.noise"); }),
              HasSubstr("config key 'gp.noise': expected a number, got 'abc'"));
  c.set("seed=-1");
  EXPECT_THAT(usage_error([&] { c.get<std::uint64_t>("seed"); }), HasSubstr("got '-1'"));
  c.set("horizon=1.5");
  EXPECT_THAT(usage_error([&] { c.get<int>("horizon"); }), HasSubstr("expected an integer"));
  c.set("verbose=maybe");
  EXPECT_THAT(usage_error([&] { c.get<bool>("verbose"); }), HasSubstr("'maybe'"));
  c.set("arms=[1, x]");
  EXPECT_THAT(usage_error([&] { c.get<std::vector<double>>("arms"); }), HasSubstr("arms[1]"));
  EXPECT_THAT(usage_error([&] { c.get<std::string>("gp"); }), HasSubstr("got a map"));
}

TEST(Config, ResolvedYamlRoundTrips) {
  Config c(defaults());
  c.set("gp.noise=0.123456789012345678");
  c.set("policy.schedule={type: linear, end: 0.01}");
  c.set("policies=[ucb1]");
  const std::string text = c.to_yaml_string();
  Config d(defaults());
  d.merge_node(YAML::Load(text), "resolved");
  EXPECT_EQ(d.to_yaml_string(), text);
  EXPECT_EQ(d.get<double>("gp.noise"), c.get<double>("gp.noise"));
  EXPECT_EQ(d.get<std::string>("policy.schedule.type"), "linear");
  EXPECT_EQ(d.get<std::vector<std::string>>("policies"), std::vector<std::string>{"ucb1"});
}

}  // namespace

TEST(Config, OpenTaggedDefaultsStartWithTheirValueAndAcceptAnyShape) {
  const auto defaults =
      YAML::Load("policy:\n  epsilon: !open {type: power, c: 1, alpha: 0.5}\n  other: 3\n");
  Config a(defaults);
  EXPECT_EQ(a.get<std::string>("policy.epsilon.type"), "power");
  a.set("policy.epsilon.alpha=0.25");  // edits inside the open node
  EXPECT_DOUBLE_EQ(a.get<double>("policy.epsilon.alpha"), 0.25);
  EXPECT_DOUBLE_EQ(a.get<double>("policy.epsilon.c"), 1.0);
  a.set("policy.epsilon.start=1.0");  // a key the default value lacked is accepted
  EXPECT_DOUBLE_EQ(a.get<double>("policy.epsilon.start"), 1.0);
  Config b(defaults);
  b.set("policy.epsilon=0.1");  // replaced wholesale by a constant
  EXPECT_DOUBLE_EQ(b.get<double>("policy.epsilon"), 0.1);
  EXPECT_THROW(b.set("policy.typo=1"), UsageError);  // the closed part stays closed
  EXPECT_EQ(b.to_yaml_string().find("!open"), std::string::npos);
}
