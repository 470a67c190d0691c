// A bandit problem and a tabular environment that live only in a test, registered at start-up of
// the maxinfo-test-policy binary: CliBandit and CliTabular tests run them end to end through
// `maxinfo bandit` and `maxinfo tabular run`, as a researcher adds an objective or an MDP.
#include <Eigen/Dense>

#include "maxinfo/bandits/test_functions.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/tabular/environments.hpp"

namespace {

namespace mb = maxinfo::bandits;
namespace mt = maxinfo::tabular;

// f(u) = -||u - 0.3||^2 on [0,1]^d, any d: maximum 0 at u = (0.3, ..., 0.3).
const bool sphere = mb::register_test_function(
    {.name = "sphere",
     .dim = 0,
     .max_value = 0.0,
     .fn =
         [](const Eigen::Ref<const Eigen::VectorXd>& u) {
           return -(u.array() - 0.3).square().sum();
         },
     .argmax = [](int d) -> Eigen::VectorXd { return Eigen::VectorXd::Constant(d, 0.3); },
     .description = "-||u - 0.3||^2 on [0,1]^d (a test-only problem, max 0)"});

// pymdptoolbox's two-state MDP (tabular::two_state_example) with episodes of env.horizon steps.
const bool two_state = mt::register_environment(
    {.info = {.name = "two-state",
              .description = "pymdptoolbox's small() MDP: 2 states, 2 actions (a test-only env)",
              .params = {{"horizon", "10"}}},
     .build = [](const mt::EnvParams& p, mt::Environment& e) {
       e.mdp = mt::two_state_example(p.gamma);
       e.horizon = p.horizon == 0 ? 10 : p.horizon;
       e.description = "two-state gamma=" + maxinfo::core::format_double(p.gamma);
     }});

}  // namespace
