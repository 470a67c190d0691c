// Where a bandit policy chooses and what it believes there: a fixed arm set (ArmDomain, over an
// ArmBelief) or the box [0,1]^d (BoxDomain, a GP with an acquisition maximiser). The policies ask
// a Domain for the greedy, most informative, uniform, optimistic or sampled choice, so each rule
// is written once for both modes (docs/theory.md §2).
#pragma once

#include <Eigen/Dense>
#include <cstdint>
#include <memory>

#include "maxinfo/bandits/belief.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/gp/acquisition_optimizer.hpp"
#include "maxinfo/gp/gaussian_process.hpp"

namespace maxinfo::bandits {

/// A choice a Domain made: an arm index on an ArmDomain; on a BoxDomain always 0, the point
/// itself being BoxDomain::chosen(). Only the Domain that returned it may observe it.
using Choice = Eigen::Index;

/// The set a policy chooses from, with the learner's belief over it (mutable per run).
class Domain {
 public:
  virtual ~Domain() = default;
  /// |D| in GP-UCB's Srinivas β_t: K for arms, the candidate count for the box.
  virtual double size() const = 0;
  /// argmax μ(x) (ties at random on arms).
  virtual Choice greedy(core::Rng& rng) = 0;
  /// argmax I(y_x; f | D), the one-step information gain (docs/theory.md §1).
  virtual Choice most_informative(core::Rng& rng) = 0;
  /// argmax σ²(x), the latent posterior variance.
  virtual Choice most_uncertain(core::Rng& rng) = 0;
  /// A uniformly random choice.
  virtual Choice uniform(core::Rng& rng) = 0;
  /// argmax μ(x) + √β σ(x); beta > 0.
  virtual Choice upper_confidence(double beta, core::Rng& rng) = 0;
  /// argmax of one joint posterior draw of f.
  virtual Choice thompson(core::Rng& rng) = 0;
  /// A finite candidate set for rules that sample (Boltzmann): every arm, or fresh uniform
  /// points of the box; returns μ there (size: the candidate count). Invalidates earlier ones.
  virtual const Eigen::VectorXd& candidates(core::Rng& rng) = 0;
  /// I(y_x; f | D) at the last candidates() set.
  virtual const Eigen::VectorXd& candidate_gain() = 0;
  /// The choice that plays candidate k of the last candidates() set.
  virtual Choice pick(Eigen::Index k) = 0;
  /// Whether a choice leaves the recommended (greedy) one; false where that is not computed
  /// (the box: its greedy point would cost a second maximisation per step).
  virtual bool leaves_greedy(Choice choice) const = 0;
  /// Folds in the observation y of a choice just made.
  virtual void observe(Choice choice, double y) = 0;
  /// The arm belief of a fixed arm set, or nullptr (the box): rules that need arms read it.
  virtual ArmBelief* arm_belief() { return nullptr; }
};

/// A fixed set of K arms and a belief over their values.
class ArmDomain final : public Domain {
 public:
  /// Takes the belief a run starts from (make_belief).
  explicit ArmDomain(std::unique_ptr<ArmBelief> belief) : belief_(std::move(belief)) {}
  double size() const override { return static_cast<double>(belief_->num_arms()); }
  Choice greedy(core::Rng& rng) override;
  Choice most_informative(core::Rng& rng) override;
  Choice most_uncertain(core::Rng& rng) override;
  Choice uniform(core::Rng& rng) override;
  Choice upper_confidence(double beta, core::Rng& rng) override;
  Choice thompson(core::Rng& rng) override;
  const Eigen::VectorXd& candidates(core::Rng&) override { return belief_->mean(); }
  const Eigen::VectorXd& candidate_gain() override { return belief_->information_gain(); }
  Choice pick(Eigen::Index k) override { return k; }
  bool leaves_greedy(Choice choice) const override { return choice != recommend(); }
  void observe(Choice arm, double y) override { belief_->observe(arm, y); }
  ArmBelief* arm_belief() override { return belief_.get(); }
  /// The arm recommended now, the first argmax of μ: simple regret is measured there.
  Eigen::Index recommend() const;
  /// The belief.
  const ArmBelief& belief() const { return *belief_; }

 private:
  std::unique_ptr<ArmBelief> belief_;
  Eigen::VectorXd score_;  // upper_confidence's scratch
};

/// What a BoxDomain maximises with and how many candidates its sampling rules draw.
struct BoxOptions {
  int dim = 2;                       // d, the box is [0,1]^d
  std::int64_t candidates = 1000;    // uniform points per candidates() call; also |D| of β_t
  int global_evaluations = 300;      // DIRECT-L budget per maximisation
  int local_evaluations = 100;       // L-BFGS polish budget
  double relative_tolerance = 1e-8;  // both stages' NLopt tolerance
  int pathwise_features = 1000;      // random Fourier features of a Thompson draw
};

/// The box [0,1]^d with a GP posterior: each criterion maximised by DIRECT-L and an L-BFGS polish
/// (gp::maximize_in_box); Thompson draws are pathwise samples on random Fourier features (Wilson
/// et al. 2020); hyperparameters refitted every model.refit_every observations.
class BoxDomain final : public Domain {
 public:
  /// An empty GP with the model's hyperparameters; seed drives the refits' random starts;
  /// horizon reserves storage.
  BoxDomain(const BoxOptions& options, const ModelSettings& model, std::uint64_t seed,
            std::int64_t horizon);
  double size() const override { return static_cast<double>(options_.candidates); }
  Choice greedy(core::Rng& rng) override;
  Choice most_informative(core::Rng& rng) override;
  Choice most_uncertain(core::Rng& rng) override;
  Choice uniform(core::Rng& rng) override;
  Choice upper_confidence(double beta, core::Rng& rng) override;
  Choice thompson(core::Rng& rng) override;
  const Eigen::VectorXd& candidates(core::Rng& rng) override;
  const Eigen::VectorXd& candidate_gain() override;
  Choice pick(Eigen::Index k) override;
  bool leaves_greedy(Choice) const override { return false; }
  void observe(Choice choice, double y) override;
  /// The point of the last choice.
  const Eigen::VectorXd& chosen() const { return chosen_; }
  /// The observed point of largest posterior mean (μ(X_n) = y − σ² α); needs one observation.
  Eigen::VectorXd recommend() const;
  /// The posterior.
  const gp::GaussianProcess& model() const { return model_; }

 private:
  Choice maximize(const gp::Objective& f);

  BoxOptions options_;
  ModelSettings settings_;
  std::uint64_t seed_;
  gp::GaussianProcess model_;
  gp::AcquisitionOptions acquisition_;
  Eigen::VectorXd lower_, upper_, chosen_;
  Eigen::MatrixXd candidates_;
  Eigen::VectorXd candidate_mean_, candidate_variance_, candidate_gain_;
};

}  // namespace maxinfo::bandits
