// core::Registry: one skeleton for every registry, one wording for an unknown name (with the
// closest name suggested), one behaviour for a duplicate, and registration through static linking.
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "maxinfo/core/registry.hpp"
#include "registry_fixture.hpp"

namespace maxinfo::testing {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

struct Named {
  std::string name;
  int id = 0;
};

core::Registry<Named> make_registry() {
  return core::Registry<Named>("policy",
                               [](const Named& n) -> const std::string& { return n.name; },
                               {{.name = "eps-maxinfo", .id = 1},
                                {.name = "eps-greedy", .id = 2},
                                {.name = "gp-ucb", .id = 3}});
}

TEST(Registry, FindsGetsAndListsInRegistrationOrder) {
  core::Registry<Named> r = make_registry();
  EXPECT_THAT(r.names(), ElementsAre("eps-maxinfo", "eps-greedy", "gp-ucb"));
  ASSERT_NE(r.find("gp-ucb"), nullptr);
  EXPECT_EQ(r.find("gp-ucb")->id, 3);
  EXPECT_EQ(r.find("gp-uc"), nullptr);
  EXPECT_EQ(r.get("eps-greedy").id, 2);
  EXPECT_EQ(r.kind(), "policy");
  // references handed out stay valid however many entries follow
  const Named* first = &r.get("eps-maxinfo");
  for (int i = 0; i < 1000; ++i) r.add({.name = "extra-" + std::to_string(i), .id = i});
  EXPECT_EQ(first, &r.get("eps-maxinfo"));
  EXPECT_EQ(r.entries().size(), 1003u);
  EXPECT_EQ(r.entries().back().name, "extra-999");
}

TEST(Registry, AnUnknownNameIsAUsageErrorWithTheClosestNameAndEveryName) {
  const core::Registry<Named> r = make_registry();
  try {
    r.get("eps-maxinf", "config key 'policies': ");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(),
                 "config key 'policies': unknown policy 'eps-maxinf'; did you mean "
                 "'eps-maxinfo'? known: eps-maxinfo, eps-greedy, gp-ucb");
  }
  try {
    r.get("banana");
    FAIL() << "no error";
  } catch (const UsageError& e) {
    EXPECT_STREQ(e.what(), "unknown policy 'banana'; known: eps-maxinfo, eps-greedy, gp-ucb");
  }
  const core::Registry<Named> none("agent",
                                   [](const Named& n) -> const std::string& { return n.name; });
  EXPECT_THROW(
      {
        try {
          none.get("sac");
        } catch (const UsageError& e) {
          EXPECT_STREQ(e.what(), "unknown agent 'sac'; none is registered");
          throw;
        }
      },
      UsageError);
}

// A duplicate or an unnamed entry is the program's mistake, not the user's: Error (exit 1), never
// UsageError (exit 2), and the registry is unchanged.
TEST(Registry, ADuplicateOrUnnamedEntryIsAnErrorAndChangesNothing) {
  core::Registry<Named> r = make_registry();
  auto error_of = [&](Named n) {
    try {
      r.add(std::move(n));
    } catch (const UsageError&) {
      return std::string("UsageError");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error_of({.name = "gp-ucb", .id = 9}),
            "registering a policy: a policy named 'gp-ucb' is already registered");
  EXPECT_EQ(error_of({.name = "", .id = 9}), "registering a policy: the entry has no name");
  EXPECT_EQ(r.entries().size(), 3u);
  EXPECT_EQ(r.get("gp-ucb").id, 3);
  core::Registry<Named> agents("agent", [](const Named& n) -> const std::string& { return n.name; },
                               {{.name = "sac"}});
  EXPECT_THROW(
      {
        try {
          agents.add({.name = "sac"});
        } catch (const Error& e) {
          EXPECT_STREQ(e.what(),
                       "registering an agent: an agent named 'sac' is already registered");
          throw;
        }
      },
      Error);
  // built-ins that repeat a name fail the same way
  EXPECT_THROW(
      core::Registry<Named>("policy", [](const Named& n) -> const std::string& { return n.name; },
                            {{.name = "a"}, {.name = "a"}}),
      Error);
}

// Golden cases of the suggestion: one substitution, insertion, deletion or neighbour swap is
// always a typo; beyond max(2, a third of the name) edits nothing is suggested; case is ignored;
// a tie goes to the first registered name.
TEST(Registry, TheSuggestionIsTheNearestNameWithinTheTypoDistance) {
  const std::vector<std::string> known = {"eps-maxinfo", "eps-greedy", "boltzmann-maxinfo",
                                          "gp-ucb", "gp-ts"};
  EXPECT_EQ(core::closest_name("eps-maxinf", known), "eps-maxinfo");    // deletion
  EXPECT_EQ(core::closest_name("eps-maxinffo", known), "eps-maxinfo");  // insertion
  EXPECT_EQ(core::closest_name("esp-maxinfo", known), "eps-maxinfo");   // swap of neighbours
  EXPECT_EQ(core::closest_name("EPS-GREEDY", known), "eps-greedy");     // case
  EXPECT_EQ(core::closest_name("gp-uc", known), "gp-ucb");
  EXPECT_EQ(core::closest_name("gp-t", known), "gp-ts");
  EXPECT_EQ(core::closest_name("gp-tx", known), "gp-ts");  // gp-ts 1 edit, gp-ucb 3
  EXPECT_EQ(core::closest_name("gp", known), "");  // 3 edits from gp-ts: over the limit of 2
  EXPECT_EQ(core::closest_name("banana", known), "");
  EXPECT_EQ(core::closest_name("boltzman", known), "");  // 9 edits from boltzmann-maxinfo
  EXPECT_EQ(core::closest_name("boltzmann-maxinf0", known), "boltzmann-maxinfo");
  EXPECT_EQ(core::closest_name("", known), "");
  EXPECT_EQ(core::closest_name(std::string(300, 'x'), known), "");
  EXPECT_EQ(core::closest_name("ab", {"ax", "ay"}), "ax");                 // a tie: the first
  EXPECT_EQ(core::closest_name("abcdefghi", {"abcdefxyz"}), "abcdefxyz");  // 3 = 9/3 edits
  EXPECT_EQ(core::closest_name("abcdefghi", {"abcdewxyz"}), "");           // 4 > 9/3
}

// tests/core/CMakeLists.txt links the same one-registration file twice: whole (WHOLE_ARCHIVE),
// and plainly, where the linker drops it since nothing references it (core/registry.hpp).
TEST(Registry, AnEntryInAStaticLibrarySurvivesWhenTheLibraryIsLinkedWhole) {
  EXPECT_THAT(sample_registry().names(), ElementsAre("alpha", "beta", "linked-whole"));
  EXPECT_EQ(sample_registry().get("linked-whole").value, 7);
  EXPECT_EQ(sample_registry().find("linked-plainly"), nullptr);
  EXPECT_THROW(register_sample({.name = "alpha"}), Error);
}

}  // namespace
}  // namespace maxinfo::testing
