#include "maxinfo/core/config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>

#include "maxinfo/core/error.hpp"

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

TEST(Config, CopiesAreIndependentInBothDirections) {
  Config base(defaults());
  base.set("gp.kernel.lengthscale=0.3");
  Config copy = base;  // copy constructor
  copy.set("gp.noise=0.5");
  copy.set("policy.schedule={type: power, alpha: 0.5}");
  EXPECT_DOUBLE_EQ(base.get<double>("gp.noise"), 0.1);
  EXPECT_TRUE(base.node("policy.schedule").IsNull());
  base.set("gp.kernel.lengthscale=0.9");
  EXPECT_DOUBLE_EQ(copy.get<double>("gp.kernel.lengthscale"), 0.3);
  EXPECT_DOUBLE_EQ(copy.get<double>("gp.noise"), 0.5);

  Config assigned(YAML::Load("other: 1"));
  assigned = base;  // copy assignment
  assigned.set("seed=7");
  EXPECT_EQ(base.get<int>("seed"), 1);
  base.set("horizon=5");
  EXPECT_EQ(assigned.get<int>("horizon"), 1000);
  EXPECT_DOUBLE_EQ(assigned.get<double>("gp.kernel.lengthscale"), 0.9);
  EXPECT_THROW(assigned.set("other=2"), UsageError);  // the defaults were copied too

  Config moved = std::move(assigned);  // moves keep the values
  EXPECT_EQ(moved.get<int>("seed"), 7);
  moved.set("seed=8");
  EXPECT_EQ(base.get<int>("seed"), 1);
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

TEST(Config, UnsignedKeysNameTheirRange) {
  Config c(defaults());
  for (const char* v : {"-1", "18446744073709551616", "abc"}) {
    c.set(std::string("seed=") + v);
    const std::string msg = usage_error([&] { c.get<std::uint64_t>("seed"); });
    EXPECT_THAT(msg, HasSubstr("config key 'seed'")) << v;
    EXPECT_THAT(msg, HasSubstr("an integer in [0, 18446744073709551615]")) << v;
    EXPECT_THAT(msg, HasSubstr(std::string("got '") + v + "'")) << v;
  }
  c.set("seed=18446744073709551615");
  EXPECT_EQ(c.get<std::uint64_t>("seed"), 18446744073709551615u);
}

TEST(Config, GetIntegerNamesTheKeysOwnRange) {
  Config c(defaults());
  c.set("horizon=twenty");
  const std::string positive =
      usage_error([&] { c.get_integer("horizon", 1, std::numeric_limits<std::int64_t>::max()); });
  EXPECT_THAT(positive,
              HasSubstr("config key 'horizon': expected a positive integer, got 'twenty'"));
  EXPECT_THAT(positive, ::testing::Not(HasSubstr("9223372036854775808")));
  EXPECT_THAT(usage_error([&] { c.get_integer("horizon", 1, 1000000); }),
              HasSubstr("config key 'horizon': expected an integer in [1, 1000000], got 'twenty'"));
  c.set("horizon=0");
  EXPECT_THAT(usage_error([&] { c.get_integer("horizon", 1, 1000000); }),
              HasSubstr("config key 'horizon': expected an integer in [1, 1000000], got '0'"));
  c.set("horizon=-3");
  EXPECT_THAT(
      usage_error([&] { c.get_integer("horizon", 0, std::numeric_limits<std::int64_t>::max()); }),
      HasSubstr("config key 'horizon': expected a non-negative integer, got '-3'"));
  c.set("horizon=250");
  EXPECT_EQ(c.get_integer("horizon", 1, 1000000), 250);
  // plain get<> of text names no C++ type range
  c.set("horizon=twenty");
  const std::string plain = usage_error([&] { c.get<std::int64_t>("horizon"); });
  EXPECT_THAT(plain, HasSubstr("config key 'horizon': expected an integer, got 'twenty'"));
  EXPECT_THAT(plain, ::testing::Not(HasSubstr("9223372036854775808")));
}

TEST(Config, DuplicateKeysInAFileAreRefusedWithFileAndLine) {
  Config c(defaults());
  const auto top = write_file("dup-top.yaml", "seed: 2\nhorizon: 20\nhorizon: 30\n");
  const std::string a = usage_error([&] { c.merge_file(top.string()); });
  EXPECT_THAT(a, HasSubstr("duplicate key 'horizon'"));
  EXPECT_THAT(a, HasSubstr(top.string() + ":3"));
  EXPECT_THAT(a, HasSubstr(top.string() + ":2"));  // where it was first given
  const auto nested =
      write_file("dup-nested.yaml", "gp:\n  kernel:\n    type: rbf\n    type: matern52\n");
  const std::string b = usage_error([&] { c.merge_file(nested.string()); });
  EXPECT_THAT(b, HasSubstr("duplicate key 'gp.kernel.type'"));
  EXPECT_THAT(b, HasSubstr(nested.string() + ":4"));
  // inside an open node and inside a list of maps too
  const auto open = write_file("dup-open.yaml", "policy:\n  schedule: {type: power, c: 1, c: 2}\n");
  EXPECT_THAT(usage_error([&] { c.merge_file(open.string()); }),
              HasSubstr("duplicate key 'policy.schedule.c'"));
  const auto list = write_file("dup-list.yaml", "policies:\n  - {name: a, name: b}\n");
  EXPECT_THAT(usage_error([&] { c.merge_file(list.string()); }),
              HasSubstr("duplicate key 'policies[0].name'"));
  for (const auto& p : {top, nested, open, list}) std::filesystem::remove(p);
  EXPECT_EQ(c.get<int>("horizon"), 1000);  // nothing was merged
}

TEST(Config, DuplicateKeysInASetFlowMapAreRefused) {
  Config c(defaults());
  const std::string msg = usage_error([&] { c.set("gp={noise: 1, noise: 2}"); });
  EXPECT_THAT(msg, HasSubstr("duplicate key 'noise'"));
  EXPECT_THAT(msg, HasSubstr("--set gp={noise: 1, noise: 2}"));
  EXPECT_THAT(usage_error([&] { c.set("policy.schedule={type: power, alpha: 1, alpha: 2}"); }),
              HasSubstr("duplicate key 'alpha'"));
  EXPECT_DOUBLE_EQ(c.get<double>("gp.noise"), 0.1);
}

TEST(Config, SetNamesTheFlagItCameFrom) {
  Config c(defaults());
  const std::string unknown = usage_error([&] { c.set("gp.nosie=1", "--vary"); });
  EXPECT_THAT(unknown, HasSubstr("(from --vary gp.nosie=1)"));
  EXPECT_THAT(unknown, ::testing::Not(HasSubstr("--set")));
  EXPECT_THAT(usage_error([&] { c.set("gp.noise", "--vary"); }),
              HasSubstr("--vary 'gp.noise': expected KEY=VALUE"));
  EXPECT_THAT(usage_error([&] { c.set("gp.noise=[1", "--vary"); }),
              HasSubstr("--vary 'gp.noise=[1': invalid YAML value"));
  EXPECT_THAT(usage_error([&] { c.set("gp.nosie=1"); }), HasSubstr("(from --set gp.nosie=1)"));
}

TEST(Config, LoadYamlFileRefusesDuplicatesAndNonFiles) {
  const auto good = write_file("load-ok.yaml", "a: 1\nb: {c: 2}\n");
  EXPECT_EQ(maxinfo::core::load_yaml_file(good.string(), "MDP file")["b"]["c"].as<int>(), 2);
  const auto dup = write_file("load-dup.yaml", "a: 1\nb:\n  c: 2\n  c: 3\n");
  const std::string msg =
      usage_error([&] { maxinfo::core::load_yaml_file(dup.string(), "MDP file"); });
  EXPECT_THAT(msg, HasSubstr("MDP file"));
  EXPECT_THAT(msg, HasSubstr("duplicate key 'b.c'"));
  EXPECT_THAT(msg, HasSubstr(dup.string() + ":4"));
  std::filesystem::remove(good);
  std::filesystem::remove(dup);
}

TEST(Config, MergeFileSaysWhatIsWrongWithAPathThatIsNotAFile) {
  Config c(defaults());
  const auto dir = std::filesystem::temp_directory_path() /
                   ("maxinfo_test_config_dir_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  EXPECT_THAT(usage_error([&] { c.merge_file(dir.string()); }), HasSubstr("is a directory"));
  const auto fifo = dir / "fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  const std::string f = usage_error([&] { c.merge_file(fifo.string()); });
  EXPECT_THAT(f, HasSubstr("is not a regular file"));
  EXPECT_THAT(f, HasSubstr(fifo.string()));
  const auto loop = dir / "loop";
  std::filesystem::create_symlink(loop, loop);
  const std::string l = usage_error([&] { c.merge_file(loop.string()); });
  EXPECT_THAT(l, HasSubstr("symbolic link"));
  EXPECT_THAT(l, HasSubstr(loop.string()));
  EXPECT_THAT(usage_error([&] { c.merge_file((dir / "missing.yaml").string()); }),
              HasSubstr("does not exist"));
  std::filesystem::remove_all(dir);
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

namespace {

TEST(Config, AHugeFileOrSetValueIsRefusedBeforeItIsParsed) {
  const auto path = std::filesystem::temp_directory_path() /
                    ("maxinfo_huge_config_" + std::to_string(::getpid()) + ".yaml");
  {
    std::ofstream out(path);
    out << "unknown_key: [";
    for (int i = 0; i < 400000; ++i) out << i << ", ";
    out << "0]\n";
  }
  maxinfo::core::Config c(YAML::Load("a: 1"));
  try {
    c.merge_file(path.string());
    FAIL() << "a 2.6 MB config was parsed";
  } catch (const maxinfo::UsageError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the limit is 1048576"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr(path.string()));
  }
  std::filesystem::remove(path);
  EXPECT_THROW(c.set("a=[" + std::string(2 << 20, '1') + "]"), maxinfo::UsageError);
}

}  // namespace

namespace {

// A "billion laughs" document: `levels` levels of `width` aliases each, so it stands for
// width^levels nodes in a few hundred bytes.
std::string nested_aliases(int levels, int width) {
  std::string text = "l0: &l0 [x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= levels; ++i) {
    text += "l" + std::to_string(i) + ": &l" + std::to_string(i) + " [";
    for (int j = 0; j < width; ++j) text += (j ? ", *l" : "*l") + std::to_string(i - 1);
    text += "]\n";
  }
  return text;
}

// Nested aliases are refused before any walk of the tree (which visits every expanded node and
// took minutes), wherever YAML is read: a file, a --set value, load_yaml_text; so is an alias
// inside the node it names (a cycle, which the walk never left).
TEST(Config, NestedAliasesAreRefusedBeforeTheTreeIsWalked) {
  const std::string bomb = nested_aliases(9, 8);  // 8^10 nodes in ~450 bytes
  const auto start = std::chrono::steady_clock::now();
  const auto path = write_file("aliases.yaml", bomb);
  Config c(defaults());
  const std::string from_file = usage_error([&] { c.merge_file(path.string()); });
  EXPECT_THAT(from_file, HasSubstr("config file '" + path.string() + "'"));
  EXPECT_THAT(from_file, HasSubstr("the alias at " + path.string() + ":"));
  EXPECT_THAT(from_file, HasSubstr("more than 1048576 nodes (the limit)"));
  EXPECT_THAT(usage_error([&] { maxinfo::core::load_yaml_file(path.string(), "MDP file"); }),
              HasSubstr("MDP file '" + path.string() + "'"));
  std::filesystem::remove(path);

  const std::string set_value =
      "{a: &a0 [x,x,x,x,x,x,x,x], b: &a1 [*a0,*a0,*a0,*a0,*a0,*a0,*a0,"
      "*a0], c: &a2 [*a1,*a1,*a1,*a1,*a1,*a1,*a1,*a1], d: &a3 [*a2,*a2,"
      "*a2,*a2,*a2,*a2,*a2,*a2], e: &a4 [*a3,*a3,*a3,*a3,*a3,*a3,*a3,*a3]"
      ", f: &a5 [*a4,*a4,*a4,*a4,*a4,*a4,*a4,*a4], g: &a6 [*a5,*a5,*a5,"
      "*a5,*a5,*a5,*a5,*a5], h: [*a6,*a6,*a6,*a6,*a6,*a6,*a6,*a6]}";
  EXPECT_THAT(usage_error([&] { c.set("policy.schedule=" + set_value); }),
              HasSubstr("--set policy.schedule="));
  EXPECT_THAT(usage_error([&] { maxinfo::core::load_yaml_text(bomb, "sweep file 'x'"); }),
              HasSubstr("sweep file 'x': the alias at line "));
  EXPECT_THAT(usage_error([&] { maxinfo::core::load_yaml_text("a: &a [1, *a]\n", "t"); }),
              HasSubstr("t: the alias at line 1 is refused: an alias names a node that contains "
                        "it (a cycle)"));
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));

  // An alias that stays small still works, and a copy of the config is independent of it.
  c.set("policy.schedule={a: &s [1, 2], b: *s}");
  EXPECT_EQ(c.node("policy.schedule")["b"][1].as<int>(), 2);
  EXPECT_EQ(maxinfo::core::load_yaml_text(nested_aliases(3, 8), "t")["l3"].size(), 8u);
}

}  // namespace
