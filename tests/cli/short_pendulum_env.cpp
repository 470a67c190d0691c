// A deep task that lives only in a test, registered at start-up of maxinfo-deep-test-agent: the
// gym pendulum with 50-step episodes, so CliDeep tests train on it through `maxinfo deep train`.
#include <memory>

#include "maxinfo/deep/envs/classic_control.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace {

namespace md = maxinfo::deep;

const bool registered = md::register_environment(
    {{"pendulum-short", "", 1, true}, [](md::ModelPtr, std::string) {
       return std::make_unique<md::TimeLimit>(std::make_unique<md::GymPendulum>(), 50);
     }});

}  // namespace
