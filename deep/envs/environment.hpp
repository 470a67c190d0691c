#pragma once

// The one environment interface of the deep module, and its wrappers.
//
// Conventions (docs/theory.md §5, dm_control's step semantics):
// - actions live in [-1, 1] in every dimension; an environment clips what it is given to that
//   box before it reaches the physics (a non-finite or wrongly sized action is an error);
// - step() returns terminated (a true end: the learner's target uses mask 0) and truncated
//   (a time limit: the episode stops but the learner still bootstraps from the last
//   observation, mask 1); dm_control tasks never terminate, they only truncate;
// - reset(seed) fixes every random draw of the episode, so equal seeds and equal actions give
//   bit-identical trajectories.

#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <string>

namespace maxinfo::deep {

// A box of per-dimension bounds; an infinite bound means "unbounded".
struct BoxSpec {
  Eigen::VectorXd low;   // lower bound per dimension
  Eigen::VectorXd high;  // upper bound per dimension

  // Number of dimensions.
  Eigen::Index size() const { return low.size(); }
};

// What one step() returns.
struct StepResult {
  Eigen::VectorXd observation;  // observation after the step
  double reward = 0.0;          // reward of the step
  bool terminated = false;      // true end of the episode: do not bootstrap
  bool truncated = false;       // time limit reached: stop, but still bootstrap
};

// An episodic control task with continuous actions in [-1, 1].
class Environment {
 public:
  virtual ~Environment() = default;

  // The task's name, e.g. "cartpole-swingup".
  virtual std::string name() const = 0;
  // Bounds of the observation vector (infinite where the task does not bound it).
  virtual const BoxSpec& observation_spec() const = 0;
  // Bounds of the action vector: always [-1, 1] per dimension.
  virtual const BoxSpec& action_spec() const = 0;
  // Starts an episode whose random draws all come from seed; returns the first observation.
  virtual Eigen::VectorXd reset(std::uint64_t seed) = 0;
  // Applies action (clipped to [-1, 1]); an error before reset() or after the episode ended.
  virtual StepResult step(const Eigen::VectorXd& action) = 0;
  // Physics steps one step() advances (for per-physics-step bookkeeping); 1 for classic control.
  virtual int physics_steps_per_step() const { return 1; }
};

// The [-1, 1]^dim action box.
BoxSpec unit_action_spec(Eigen::Index dim);

// Checks size and finiteness of action against spec (throws Error naming env) and returns it
// clipped to the spec's box.
Eigen::VectorXd checked_clipped_action(const BoxSpec& spec, const Eigen::VectorXd& action,
                                       const std::string& env);

// Base of the wrappers: forwards everything to the wrapped environment.
class Wrapper : public Environment {
 public:
  // Wraps inner (must not be null).
  explicit Wrapper(std::unique_ptr<Environment> inner);
  // The wrapped environment's name.
  std::string name() const override { return inner_->name(); }
  // The wrapped environment's observation spec.
  const BoxSpec& observation_spec() const override { return inner_->observation_spec(); }
  // The wrapped environment's action spec.
  const BoxSpec& action_spec() const override { return inner_->action_spec(); }
  // Resets the wrapped environment.
  Eigen::VectorXd reset(std::uint64_t seed) override { return inner_->reset(seed); }
  // Steps the wrapped environment.
  StepResult step(const Eigen::VectorXd& action) override { return inner_->step(action); }
  // The wrapped environment's physics steps per step.
  int physics_steps_per_step() const override { return inner_->physics_steps_per_step(); }
  // The wrapped environment, read-only.
  const Environment& inner() const { return *inner_; }

 protected:
  std::unique_ptr<Environment> inner_;  // the wrapped environment
};

// Repeats each action `repeat` times, summing the rewards; stops early when the inner episode
// ends (like maxinforl's RepeatAction, return_total_reward=True).
class ActionRepeat : public Wrapper {
 public:
  // Wraps inner; repeat >= 1 (UsageError otherwise).
  ActionRepeat(std::unique_ptr<Environment> inner, int repeat);
  // Steps the inner environment up to repeat times with the same action.
  StepResult step(const Eigen::VectorXd& action) override;
  // The inner physics steps per step times repeat.
  int physics_steps_per_step() const override;
  // The repeat count.
  int repeat() const { return repeat_; }

 private:
  int repeat_;
};

// Subtracts cost * ||a||_2 (a clipped to [-1, 1]) from every inner step's reward; placed inside
// ActionRepeat, as the official code does, the cost is paid once per physics step.
class ActionCost : public Wrapper {
 public:
  // Wraps inner; cost >= 0 and finite (UsageError otherwise).
  ActionCost(std::unique_ptr<Environment> inner, double cost);
  // Steps the inner environment and subtracts the action cost from its reward.
  StepResult step(const Eigen::VectorXd& action) override;
  // The cost coefficient K.
  double cost() const { return cost_; }

 private:
  double cost_;
};

// Sets truncated after max_steps steps of this wrapper (counted after any inner repeat).
// Truncation is not termination: the learner must still bootstrap from the final observation.
class TimeLimit : public Wrapper {
 public:
  // Wraps inner; max_steps >= 1 (UsageError otherwise).
  TimeLimit(std::unique_ptr<Environment> inner, int max_steps);
  // Resets the step counter and the inner environment.
  Eigen::VectorXd reset(std::uint64_t seed) override;
  // Steps the inner environment; truncated once max_steps steps were taken.
  StepResult step(const Eigen::VectorXd& action) override;
  // The step limit.
  int max_steps() const { return max_steps_; }
  // Steps taken in the current episode.
  int elapsed_steps() const { return elapsed_; }

 private:
  int max_steps_;
  int elapsed_ = 0;
};

}  // namespace maxinfo::deep
