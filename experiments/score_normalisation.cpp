#include "experiments/score_normalisation.hpp"

#include <cmath>

#include "experiments/sweep_file.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::experiments {

const std::vector<ScoreRange>& score_ranges() {
  static const std::vector<ScoreRange> table = [] {
    std::vector<ScoreRange> t = {
        // −(θ² + .1 θ̇² + .001 u²) ≥ −(π² + .1·8² + .001·2²) = −16.2736 per step, 200 steps
        {"pendulum", -3254.7392, 0.0,
         "gym Pendulum-v1: the reward's bounds (|θ| ≤ π, |θ̇| ≤ 8, |u| ≤ 2) over 200 steps"},
        // at worst −.1 u² with |u| ≤ 1 on all 999 steps; at best the goal's 100
        {"mountaincar-continuous", -99.9, 100.0,
         "gym MountainCarContinuous-v0: −.1 per step at full throttle for 999 steps, 100 at the "
         "goal"}};
    // dm_control: a reward in [0, 1] on each of 1000 physics steps, whatever the action repeat
    for (const char* task : {"pendulum-swingup",
                             "cartpole-balance",
                             "cartpole-balance_sparse",
                             "cartpole-swingup",
                             "cartpole-swingup_sparse",
                             "point_mass-easy",
                             "reacher-easy",
                             "reacher-hard",
                             "acrobot-swingup",
                             "acrobot-swingup_sparse",
                             "ball_in_cup-catch",
                             "cheetah-run",
                             "finger-spin",
                             "finger-turn_easy",
                             "finger-turn_hard",
                             "hopper-stand",
                             "hopper-hop",
                             "walker-stand",
                             "walker-walk",
                             "walker-run",
                             "humanoid-stand",
                             "humanoid-walk",
                             "humanoid-run",
                             "quadruped-walk",
                             "quadruped-run"})
      t.push_back({task, 0.0, 1000.0, "dm_control: reward in [0, 1] per physics step, 1000 steps"});
    return t;
  }();
  return table;
}

std::optional<ScoreRange> find_score_range(const std::string& task) {
  for (const ScoreRange& r : score_ranges())
    if (r.task == task) return r;
  return std::nullopt;
}

std::map<std::string, ScoreRange> parse_normalize(const YAML::Node& node,
                                                  const std::string& origin) {
  std::map<std::string, ScoreRange> out;
  if (!node.IsMap())
    usage_fail(origin + ": key 'normalize': expected a map {TASK: [LOW, HIGH], ...}, got " +
               sweep_yaml_text(node));
  for (const auto& kv : node) {
    const std::string task = kv.first.Scalar();
    const std::string key = origin + ": key 'normalize." + task + "'";
    const YAML::Node& v = kv.second;
    if (!v.IsSequence() || v.size() != 2)
      usage_fail(key + ": expected [LOW, HIGH] (the returns that map to 0 and 1), got " +
                 sweep_yaml_text(v));
    const std::optional<double> lo_v =
        v[0].IsScalar() ? core::parse_double(v[0].Scalar()) : std::nullopt;
    const std::optional<double> hi_v =
        v[1].IsScalar() ? core::parse_double(v[1].Scalar()) : std::nullopt;
    if (!lo_v || !hi_v)
      usage_fail(key + ": expected two numbers [LOW, HIGH], got " + sweep_yaml_text(v));
    const double lo = *lo_v, hi = *hi_v;
    if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
      usage_fail(key + ": expected finite LOW < HIGH, got [" + core::format_double(lo) + ", " +
                 core::format_double(hi) + "]");
    out[task] = {task, lo, hi, "the sweep's normalize:"};
  }
  return out;
}

}  // namespace maxinfo::experiments
