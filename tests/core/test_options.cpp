// core::OptionsReader: each reader's accepted values, and the one refusal wording every module
// shares with core::Config ("config key 'KEY': expected WHAT, got 'VALUE'").
#include "maxinfo/core/options.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <string>

#include "maxinfo/core/config.hpp"
#include "maxinfo/core/error.hpp"

namespace maxinfo::core {
namespace {

using ::testing::HasSubstr;

std::string refusal(const std::function<void()>& f) {
  try {
    f();
  } catch (const UsageError& e) {
    return e.what();
  }
  return "(no error)";
}

const YAML::Node kBlock = YAML::Load(R"(
rate: 0.5
zero: 0
negative: -3
text: abc
huge: 1e400
count: 7
hexish: 0x10
exp: 1e3
on: true
widths: [64, 32]
bad_widths: [64, 0]
word: auto
nothing: ~
)");

TEST(OptionsReader, ReadsInRangeValuesAndRefusesTheRestNamingKeyRangeAndValue) {
  const OptionsReader r(kBlock, "agent.x");
  EXPECT_EQ(r.number("rate"), 0.5);
  EXPECT_EQ(r.positive("rate"), 0.5);
  EXPECT_EQ(r.integer("count", 1, 10), 7);
  EXPECT_TRUE(r.flag("on"));
  EXPECT_EQ(r.positive_integers("widths", "widths"), (std::vector<std::int64_t>{64, 32}));
  EXPECT_TRUE(r.is("word", "auto"));
  EXPECT_FALSE(r.is("rate", "auto"));
  EXPECT_TRUE(r.has("rate"));
  EXPECT_FALSE(r.has("nothing"));
  EXPECT_FALSE(r.has("absent"));
  EXPECT_EQ(r.dotted("rate"), "agent.x.rate");

  EXPECT_EQ(refusal([&] { r.positive("zero"); }),
            "config key 'agent.x.zero': expected a number > 0, got '0'");
  EXPECT_EQ(refusal([&] {
              r.number(
                  "rate", [](double x) { return x > 1; }, "a number > 1");
            }),
            "config key 'agent.x.rate': expected a number > 1, got '0.5'");
  EXPECT_THAT(refusal([&] { r.number("text"); }), HasSubstr("expected a number, got 'abc'"));
  EXPECT_THAT(refusal([&] { r.number("huge"); }), HasSubstr("got '1e400'"));  // not finite
  EXPECT_THAT(refusal([&] { r.number("absent"); }), HasSubstr("config key 'agent.x.absent'"));
  // The integer ranges' words, as core::Config::get_integer has always said them.
  const auto max = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(refusal([&] { r.integer("negative", 1, max); }),
            "config key 'agent.x.negative': expected a positive integer, got '-3'");
  EXPECT_THAT(refusal([&] { r.integer("negative", 0, max); }),
              HasSubstr("expected a non-negative integer, got '-3'"));
  EXPECT_THAT(refusal([&] { r.integer("count", 8, max); }),
              HasSubstr("expected an integer >= 8, got '7'"));
  EXPECT_THAT(refusal([&] { r.integer("count", 1, 5); }),
              HasSubstr("expected an integer in [1, 5], got '7'"));
  // Only plain decimal integers: no hexadecimal, no exponent, no fraction.
  for (const char* k : {"hexish", "exp", "rate", "text"})
    EXPECT_THAT(refusal([&] { r.integer(k, 0, max); }), HasSubstr("expected a non-negative")) << k;
  EXPECT_THAT(refusal([&] { r.flag("rate"); }), HasSubstr("expected true or false, got '0.5'"));
  EXPECT_THAT(refusal([&] { r.positive_integers("bad_widths", "layer widths"); }),
              HasSubstr("config key 'agent.x.bad_widths': expected layer widths, got"));
  EXPECT_THAT(refusal([&] { r.refuse("word", "one of a, b"); }),
              HasSubstr("config key 'agent.x.word': expected one of a, b, got 'auto'"));
  // A reader at the top level names the key alone.
  EXPECT_EQ(refusal([&] { OptionsReader(kBlock, "").positive("zero"); }),
            "config key 'zero': expected a number > 0, got '0'");
}

// Config's type errors, Config::get_integer and the reader word a bad value the same way.
TEST(OptionsReader, ConfigTypeErrorsGetIntegerAndTheReaderShareOneWording) {
  Config c(YAML::Load("run: {horizon: 10, rate: 0.5}\n"));
  c.set("run.horizon=twenty");
  const std::string from_config = refusal([&] { c.get_integer("run.horizon", 1, 1000); });
  const std::string from_reader =
      refusal([&] { OptionsReader(c.root()["run"], "run").integer("horizon", 1, 1000); });
  EXPECT_EQ(from_config,
            "config key 'run.horizon': expected an integer in [1, 1000], got 'twenty'");
  EXPECT_EQ(from_reader, from_config);
  c.set("run.rate=abc");
  EXPECT_EQ(refusal([&] { c.get<double>("run.rate"); }),
            refusal([&] { OptionsReader(c.root()["run"], "run").number("rate"); }));
  EXPECT_THAT(refusal([&] { c.get_integer("run.nope", 1, 10); }), HasSubstr("does not exist"));
  c.set("run.horizon=250");
  EXPECT_EQ(c.get_integer("run.horizon", 1, 1000), 250);
}

}  // namespace
}  // namespace maxinfo::core
