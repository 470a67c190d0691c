// `maxinfo deep compare-model`: a task on its built-in MJCF and on a user's MJCF (dm_control's own
// XML, an edited copy) side by side under the same seeds and actions, reporting the largest
// difference in any observation or reward (docs/deep.md).
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>

#include "experiments/commands.hpp"
#include "experiments/common.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/envs/registry.hpp"

namespace maxinfo::experiments {
namespace {

// The flags of `deep compare-model`.
struct CompareModelOptions {
  std::string env, model;
  std::int64_t episodes = 3, steps = 0;  // steps 0: whole episodes
  std::uint64_t seed = 0;
};

// The largest |a − b| entry, or infinity when the sizes differ.
double largest_difference(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) return std::numeric_limits<double>::infinity();
  return a.size() == 0 ? 0.0 : (a - b).cwiseAbs().maxCoeff();
}

// One episode of both environments under uniform actions from rng; returns the largest
// difference and sets first_step to the first step (0: the reset) with a nonzero one, or -1.
double compare_episode(deep::Environment& ours, deep::Environment& theirs, std::uint64_t seed,
                       std::int64_t steps, core::Rng& rng, std::int64_t& first_step,
                       double& return_ours, double& return_theirs) {
  double worst = largest_difference(ours.reset(seed), theirs.reset(seed));
  first_step = worst > 0.0 ? 0 : -1;
  return_ours = return_theirs = 0.0;
  const Eigen::Index nu = ours.action_spec().size();
  for (std::int64_t t = 1; steps == 0 || t <= steps; ++t) {
    Eigen::VectorXd a(nu);
    for (Eigen::Index k = 0; k < nu; ++k) a[k] = 2.0 * core::uniform01(rng) - 1.0;
    const deep::StepResult r = ours.step(a), s = theirs.step(a);
    return_ours += r.reward;
    return_theirs += s.reward;
    const double d =
        std::max(largest_difference(r.observation, s.observation), std::abs(r.reward - s.reward));
    if (d > 0.0 && first_step < 0) first_step = t;
    worst = std::max(worst, d);
    if (r.terminated || r.truncated || s.terminated || s.truncated) break;
  }
  return worst;
}

int compare_model_command(const CompareModelOptions& o) {
  if (o.episodes < 1) usage_fail("--episodes = " + std::to_string(o.episodes) + ": expected >= 1");
  if (o.steps < 0) usage_fail("--steps = " + std::to_string(o.steps) + ": expected >= 0");
  if (deep::environment_info(o.env).asset.empty())
    usage_fail("--env " + o.env + ": a classic-control task has no MJCF model to compare");
  const auto ours = deep::make_environment(o.env);
  const auto theirs = deep::make_environment(o.env, o.model);
  if (ours->observation_spec().size() != theirs->observation_spec().size() ||
      ours->action_spec().size() != theirs->action_spec().size())
    usage_fail("--model " + o.model + ": observations " +
               std::to_string(theirs->observation_spec().size()) + " and actions " +
               std::to_string(theirs->action_spec().size()) + " where " + o.env + " has " +
               std::to_string(ours->observation_spec().size()) + " and " +
               std::to_string(ours->action_spec().size()));
  core::Rng rng = core::make_rng(o.seed, {core::stream_id(core::StreamPurpose::policy)});
  std::cout << o.env << ": the built-in " << deep::environment_info(o.env).asset << " against "
            << o.model << ", seeds " << o.seed << ".." << o.seed + o.episodes - 1
            << ", uniform random actions\n";
  double worst = 0.0;
  for (std::int64_t e = 0; e < o.episodes; ++e) {
    std::int64_t first = -1;
    double ret_ours = 0.0, ret_theirs = 0.0;
    const double d = compare_episode(*ours, *theirs, o.seed + static_cast<std::uint64_t>(e),
                                     o.steps, rng, first, ret_ours, ret_theirs);
    worst = std::max(worst, d);
    std::cout << "  episode " << e << ": return " << std::setprecision(17) << ret_ours << " vs "
              << ret_theirs << ", max |difference| " << std::setprecision(3) << d
              << (first >= 0 ? ", first at step " + std::to_string(first) : "") << "\n";
  }
  std::cout << (worst == 0.0 ? "identical: every observation and reward agrees to the last digit"
                             : "different: max |difference| ")
            << (worst == 0.0 ? "" : (std::ostringstream() << std::setprecision(3) << worst).str())
            << "\n";
  return worst == 0.0 ? 0 : 1;
}

}  // namespace

void add_compare_model_subcommand(CLI::App& deep_cmd, CommandRunner& runner) {
  auto* cmd = deep_cmd.add_subcommand(
      "compare-model", "Run a task on its built-in MJCF and on another side by side");
  auto o = std::make_shared<CompareModelOptions>();
  cmd->add_option("--env", o->env, "A MuJoCo task")->required();
  cmd->add_option("--model", o->model,
                  "The other MJCF file, e.g. dm_control's own suite/TASK.xml beside its common/")
      ->required();
  cmd->add_option("--episodes", o->episodes, "Episodes (default 3), seeds SEED, SEED+1, ...");
  cmd->add_option("--steps", o->steps, "Control steps per episode (default 0: whole episodes)");
  add_seed_option(*cmd, o->seed, "First episode seed; the actions' seed (default 0)");
  cmd->footer(
      "Exit status 0 when every observation and reward agrees to the last digit, 1 when any "
      "differs (it prints the largest difference and the first step it appears at), 2 on a bad "
      "argument or a model that cannot serve the task.\nExample: maxinfo deep compare-model "
      "--env walker-run --model ~/dm_control/dm_control/suite/walker.xml");
  cmd->callback([o, &runner] { runner = [o] { return compare_model_command(*o); }; });
}

}  // namespace maxinfo::experiments
