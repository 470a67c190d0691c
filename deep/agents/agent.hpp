#pragma once

// The agent interface the trainer drives (Acme's actor/learner split kept in one object: act()
// is the actor, update() the learner; the replay buffer and the environment loop live outside).

#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

#include "maxinfo/deep/nets/replay_buffer.hpp"

namespace torch::serialize {
class OutputArchive;
class InputArchive;
}  // namespace torch::serialize

namespace maxinfo::deep {

// A SAC-family agent on continuous actions in [-1, 1].
class Agent {
 public:
  virtual ~Agent() = default;
  // The registry name ("sac", "maxinfosac", ...).
  virtual std::string name() const = 0;
  // The exploring action at training step `step` (1-based) of a run of `horizon` steps.
  virtual Eigen::VectorXd act(const Eigen::VectorXd& obs, std::int64_t step,
                              std::int64_t horizon) = 0;
  // The deterministic evaluation action (the evaluated policy's tanh(mean)).
  virtual Eigen::VectorXd evaluate(const Eigen::VectorXd& obs) = 0;
  // One gradient update on batch; when want_metrics, returns metric_names()'s values (else
  // nothing, so no device-to-host copies are made for unlogged steps).
  virtual std::vector<double> update(const TransitionBatch& batch, bool want_metrics) = 0;
  // The train.csv columns update() fills, in order.
  virtual std::vector<std::string> metric_names() const = 0;
  // Writes networks, optimisers, normalisers, temperatures and RNG states into archive.
  virtual void save(torch::serialize::OutputArchive& archive) const = 0;
  // Restores what save() wrote; Error on a shape mismatch.
  virtual void load(torch::serialize::InputArchive& archive) = 0;
};

}  // namespace maxinfo::deep
