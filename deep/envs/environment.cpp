#include "maxinfo/deep/envs/environment.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

BoxSpec unit_action_spec(Eigen::Index dim) {
  return BoxSpec{Eigen::VectorXd::Constant(dim, -1.0), Eigen::VectorXd::Constant(dim, 1.0)};
}

Eigen::VectorXd checked_clipped_action(const BoxSpec& spec, const Eigen::VectorXd& action,
                                       const std::string& env) {
  if (action.size() != spec.size()) {
    fail(env + ": action has " + std::to_string(action.size()) + " entries, the task takes " +
         std::to_string(spec.size()));
  }
  for (Eigen::Index i = 0; i < action.size(); ++i) {
    if (!std::isfinite(action[i])) {
      fail(env + ": action[" + std::to_string(i) + "] is not finite");
    }
  }
  return action.cwiseMax(spec.low).cwiseMin(spec.high);
}

Wrapper::Wrapper(std::unique_ptr<Environment> inner) : inner_(std::move(inner)) {
  if (!inner_) fail("environment wrapper: the wrapped environment is null");
}

ActionRepeat::ActionRepeat(std::unique_ptr<Environment> inner, int repeat)
    : Wrapper(std::move(inner)), repeat_(repeat) {
  if (repeat < 1) {
    usage_fail("env.action_repeat = " + std::to_string(repeat) + ": must be an integer >= 1");
  }
}

StepResult ActionRepeat::step(const Eigen::VectorXd& action) {
  StepResult total;
  for (int i = 0; i < repeat_; ++i) {
    StepResult r = inner_->step(action);
    total.reward += r.reward;
    total.observation = std::move(r.observation);
    total.terminated = r.terminated;
    total.truncated = r.truncated;
    if (r.terminated || r.truncated) break;
  }
  return total;
}

int ActionRepeat::physics_steps_per_step() const {
  return repeat_ * inner_->physics_steps_per_step();
}

ActionCost::ActionCost(std::unique_ptr<Environment> inner, double cost)
    : Wrapper(std::move(inner)), cost_(cost) {
  if (!(cost >= 0.0) || !std::isfinite(cost)) {
    usage_fail("env.action_cost = " + std::to_string(cost) + ": must be finite and >= 0");
  }
}

StepResult ActionCost::step(const Eigen::VectorXd& action) {
  const Eigen::VectorXd a = checked_clipped_action(action_spec(), action, name());
  StepResult r = inner_->step(a);
  r.reward -= cost_ * a.norm();
  return r;
}

TimeLimit::TimeLimit(std::unique_ptr<Environment> inner, int max_steps)
    : Wrapper(std::move(inner)), max_steps_(max_steps) {
  if (max_steps < 1) {
    usage_fail("env.max_steps = " + std::to_string(max_steps) + ": must be an integer >= 1");
  }
}

Eigen::VectorXd TimeLimit::reset(std::uint64_t seed) {
  elapsed_ = 0;
  return inner_->reset(seed);
}

StepResult TimeLimit::step(const Eigen::VectorXd& action) {
  if (elapsed_ >= max_steps_) {
    fail(name() + ": step() after the time limit of " + std::to_string(max_steps_) +
         " steps; call reset() first");
  }
  StepResult r = inner_->step(action);
  ++elapsed_;
  if (elapsed_ >= max_steps_ && !r.terminated) r.truncated = true;
  return r;
}

}  // namespace maxinfo::deep
