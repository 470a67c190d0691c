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
#include "maxinfo/core/numeric_text.hpp"
#include "refusal.hpp"

namespace maxinfo::core {
namespace {

using ::testing::HasSubstr;

using testing::refusal;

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

// A leading 0 or a 0x/0o/0b prefix is refused wherever an integer is read, never read as
// octal or hex (yaml-cpp's as<> read [010] as 8 and [0x10] as 16) nor as decimal.
TEST(OptionsReader, IntegersWithALeadingZeroOrABasePrefixAreRefusedNamingKeyAndValue) {
  const YAML::Node block = YAML::Load(
      "octal: 010\nhex: 0x10\nminus: -07\nzero: 0\nplus: +5\n"
      "widths_octal: [64, 010]\nwidths_hex: [0x10]\nwidths_ok: [64, 32]\n");
  const OptionsReader r(block, "agent");
  const auto max = std::numeric_limits<std::int64_t>::max();
  EXPECT_EQ(refusal([&] { r.integer("octal", 1, max); }),
            "config key 'agent.octal': expected a positive integer written in plain decimal (no "
            "leading 0, no 0x, 0o or 0b: 010 is not read as octal), got '010'");
  EXPECT_THAT(refusal([&] { r.integer("hex", 0, 100); }),
              HasSubstr("expected an integer in [0, 100] written in plain decimal"));
  EXPECT_THAT(refusal([&] { r.integer("minus", -10, 10); }), HasSubstr("got '-07'"));
  EXPECT_EQ(r.integer("zero", 0, max), 0);
  EXPECT_EQ(r.integer("plus", 0, max), 5);
  EXPECT_EQ(refusal([&] { r.positive_integers("widths_octal", "layer widths"); }),
            "config key 'agent.widths_octal[1]': expected a positive integer written in plain "
            "decimal (no leading 0, no 0x, 0o or 0b: 010 is not read as octal), got '010'");
  EXPECT_THAT(refusal([&] { r.positive_integers("widths_hex", "layer widths"); }),
              HasSubstr("'agent.widths_hex[0]'"));
  EXPECT_EQ(r.positive_integers("widths_ok", "layer widths"), (std::vector<std::int64_t>{64, 32}));

  // Config's integer getters say the same, for signed and unsigned types.
  Config c(YAML::Load("run: {horizon: 10, seed: 1}\n"));
  c.set("run.horizon=010");
  EXPECT_THAT(refusal([&] { c.get<std::int64_t>("run.horizon"); }),
              HasSubstr("config key 'run.horizon': expected an integer written in plain decimal"));
  EXPECT_THAT(refusal([&] { c.get<int>("run.horizon"); }), HasSubstr("got '010'"));
  EXPECT_THAT(refusal([&] { c.get_integer("run.horizon", 1, 1000); }),
              HasSubstr("expected an integer in [1, 1000] written in plain decimal"));
  c.set("run.seed=0x10");
  EXPECT_THAT(refusal([&] { c.get<std::uint64_t>("run.seed"); }),
              HasSubstr("written in plain decimal (no leading 0, no 0x, 0o or 0b: 010 is not "
                        "read as octal), got '0x10'"));
  c.set("run.seed=10");
  EXPECT_EQ(c.get<std::uint64_t>("run.seed"), 10u);
}

TEST(NumericText, NonDecimalIntegerSpellings) {
  using maxinfo::core::is_non_decimal_integer;
  for (const char* t : {"010", "00", "-010", "+07", "0x10", "0X1f", "0o17", "0b101", " 010 "})
    EXPECT_TRUE(is_non_decimal_integer(t)) << t;
  for (const char* t : {"0", "-0", "10", "0.5", "010.5", "1e3", "0x", "abc", "", "0xg"})
    EXPECT_FALSE(is_non_decimal_integer(t)) << t;
}

}  // namespace
}  // namespace maxinfo::core
