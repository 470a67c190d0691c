// core::OptionSchema: one declaration gives the parse, the defaults and the doc rows, and they
// agree: parsing the declared defaults gives the struct's own initial values.
#include "maxinfo/core/option_schema.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "refusal.hpp"

namespace maxinfo::core {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct Inner {
  double rate = 0.25;
  bool tune = true;
};

struct Options {
  std::int64_t count = 3;
  double scale = 1.5;
  std::vector<int> widths = {8, 4};
  bool on = false;
  Inner inner;
  std::shared_ptr<const Schedule> epsilon;
  bool target_auto = true;
  double target = 0.0;
};

OptionSchema<Inner> inner_schema() {
  OptionSchema<Inner> s;
  s.positive("inner.rate", &Inner::rate, "0.25", "a rate")
      .flag("inner.tune", &Inner::tune, "true", "whether to tune");
  return s;
}

OptionSchema<Options> schema() {
  OptionSchema<Options> s;
  s.integer("count", &Options::count, "3", "how many", 1, 10)
      .number("scale", &Options::scale, "1.5", "a scale", "a number in [1, 2]",
              [](double x) { return x >= 1 && x <= 2; })
      .positive_integers("widths", &Options::widths, "[8, 4]", "layer widths",
                         "a list of positive widths")
      .flag("on", &Options::on, "false", "a switch")
      .include(inner_schema(), &Options::inner)
      .probability_schedule("epsilon", &Options::epsilon, "!open {type: power, c: 1.0, alpha: 0.5}",
                            "a rate")
      .option({.key = "target",
               .accepts = "'auto' or a finite number",
               .default_yaml = "auto",
               .doc = "a target"},
              [](const OptionsReader& r, const std::string& k, Options& o) {
                o.target_auto = r.is(k, "auto");
                if (!o.target_auto) o.target = r.number(k, {}, "'auto' or a finite number");
              });
  return s;
}

using testing::refusal;

YAML::Node with(const std::string& key, const std::string& value) {
  YAML::Node d = schema().defaults();
  if (key.find('.') == std::string::npos) {
    d[key] = YAML::Load(value);
  } else {
    d[key.substr(0, key.find('.'))][key.substr(key.find('.') + 1)] = YAML::Load(value);
  }
  return d;
}

TEST(OptionSchema, DefaultsAreOneMapInDeclarationOrderWithNestedKeysInFlowStyle) {
  YAML::Emitter out;
  out << schema().defaults();
  EXPECT_EQ(std::string(out.c_str()),
            "count: 3\nscale: 1.5\nwidths: [8, 4]\non: false\ninner: {rate: 0.25, tune: true}\n"
            "epsilon: !<!open> {type: power, c: 1.0, alpha: 0.5}\ntarget: auto");
}

TEST(OptionSchema, ParsingTheDeclaredDefaultsGivesTheStructsInitialValues) {
  const Options o = schema().parse(schema().defaults(), "agent");
  const Options fresh;
  EXPECT_EQ(o.count, fresh.count);
  EXPECT_EQ(o.scale, fresh.scale);
  EXPECT_EQ(o.widths, fresh.widths);
  EXPECT_EQ(o.on, fresh.on);
  EXPECT_EQ(o.inner.rate, fresh.inner.rate);
  EXPECT_EQ(o.inner.tune, fresh.inner.tune);
  EXPECT_TRUE(o.target_auto);
  ASSERT_NE(o.epsilon, nullptr);
  EXPECT_DOUBLE_EQ(o.epsilon->value(4, 100), 0.5);  // c t^-1/2
}

TEST(OptionSchema, ParseReadsEveryValueIntoItsMember) {
  YAML::Node d = with("count", "7");
  d["inner"]["rate"] = 2.0;
  d["target"] = -3.5;
  d["widths"] = YAML::Load("[2, 3, 5]");
  const Options o = schema().parse(d, "agent");
  EXPECT_EQ(o.count, 7);
  EXPECT_EQ(o.inner.rate, 2.0);
  EXPECT_FALSE(o.target_auto);
  EXPECT_EQ(o.target, -3.5);
  EXPECT_THAT(o.widths, ElementsAre(2, 3, 5));
}

TEST(OptionSchema, RefusalsNameTheFullDottedKeyTheValueAndWhatIsAllowed) {
  const OptionSchema<Options> s = schema();
  EXPECT_EQ(refusal([&] { s.parse(with("count", "2.5"), "agent"); }),
            "config key 'agent.count': expected an integer in [1, 10], got '2.5'");
  EXPECT_EQ(refusal([&] { s.parse(with("count", "11"), "agent"); }),
            "config key 'agent.count': expected an integer in [1, 10], got '11'");
  EXPECT_EQ(refusal([&] { s.parse(with("scale", "3"), "agent"); }),
            "config key 'agent.scale': expected a number in [1, 2], got '3'");
  EXPECT_EQ(refusal([&] { s.parse(with("inner.rate", "0"), "agent"); }),
            "config key 'agent.inner.rate': expected a number > 0, got '0'");
  EXPECT_EQ(refusal([&] { s.parse(with("on", "maybe"), "agent"); }),
            "config key 'agent.on': expected true or false, got 'maybe'");
  EXPECT_THAT(refusal([&] { s.parse(with("target", "high"), "agent"); }),
              HasSubstr("config key 'agent.target': expected 'auto' or a finite number"));
  EXPECT_THAT(refusal([&] { s.parse(with("epsilon", "2"), "agent"); }), HasSubstr("agent.epsilon"));
  EXPECT_EQ(refusal([&] { s.parse(with("inner", "0.5"), "agent"); }),
            "config key 'agent.inner': expected a map of options, got '0.5'");
  // A nested map that is missing altogether: its options read as missing, named in full.
  YAML::Node d = schema().defaults();
  d.remove("inner");
  EXPECT_THAT(refusal([&] { s.parse(d, "agent"); }), HasSubstr("'agent.inner.rate'"));
}

TEST(OptionSchema, TheDocRowsCarryWhatTheParseAccepts) {
  const std::vector<OptionDoc> docs = schema().docs();
  ASSERT_EQ(docs.size(), 8u);
  EXPECT_EQ(docs[0].key, "count");
  EXPECT_EQ(docs[0].accepts, "an integer in [1, 10]");
  EXPECT_EQ(docs[4].key, "inner.rate");
  EXPECT_EQ(docs[4].accepts, "a number > 0");
  EXPECT_THAT(top_level_keys(docs),
              ElementsAre("count", "scale", "widths", "on", "inner", "epsilon", "target"));
}

TEST(OptionSchema, JoinKeepsTheFirstDeclarationOfAKey) {
  const std::vector<OptionDoc> a = {{.key = "x", .default_yaml = "1"},
                                    {.key = "y.z", .default_yaml = "2"}};
  const std::vector<OptionDoc> b = {{.key = "x", .default_yaml = "9"},
                                    {.key = "w", .default_yaml = "3"}};
  const std::vector<OptionDoc> j = join_options(a, b);
  ASSERT_EQ(j.size(), 3u);
  EXPECT_EQ(j[0].default_yaml, "1");
  EXPECT_EQ(j[2].key, "w");
  YAML::Emitter out;
  out << defaults_of(j);
  EXPECT_EQ(std::string(out.c_str()), "x: 1\ny: {z: 2}\nw: 3");
}

TEST(OptionSchema, AKeyDeclaredAsAValueAndAMapIsAProgramError) {
  const std::vector<OptionDoc> bad = {{.key = "x", .default_yaml = "1"},
                                      {.key = "x.y", .default_yaml = "2"}};
  EXPECT_THROW(defaults_of(bad), Error);
}

TEST(OptionSchema, IntegerRangeTextMatchesTheReadersRefusal) {
  EXPECT_EQ(integer_range_text(1, std::numeric_limits<std::int64_t>::max()), "a positive integer");
  EXPECT_EQ(integer_range_text(0, std::numeric_limits<std::int64_t>::max()),
            "a non-negative integer");
  EXPECT_EQ(integer_range_text(2, std::numeric_limits<std::int64_t>::max()), "an integer >= 2");
  const YAML::Node n = YAML::Load("{k: 0}");
  EXPECT_EQ(refusal([&] { OptionsReader(n, "b").integer("k", 1); }),
            "config key 'b.k': expected " + integer_range_text(1, INT64_MAX) + ", got '0'");
}

}  // namespace
}  // namespace maxinfo::core
