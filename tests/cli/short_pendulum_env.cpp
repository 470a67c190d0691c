// A deep task that lives only in a test, registered at start-up of maxinfo-deep-test-agent: the
// gym pendulum with 50-step episodes, so CliDeep tests train on it through `maxinfo deep train`.
#include <memory>

#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace {

namespace md = maxinfo::deep;

const bool registered = md::register_environment(
    {.info = {.name = "pendulum-short", .default_action_repeat = 1, .logs_pendulum_states = true},
     .make = [](md::ModelPtr, std::string) {
       return std::make_unique<md::TimeLimit>(std::make_unique<md::GymPendulum>(), 50);
     }});

}  // namespace
