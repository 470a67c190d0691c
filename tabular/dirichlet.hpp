// The Dirichlet and Gaussian information gains of docs/theory.md §1, for the tabular posterior.
#pragma once

#include <cstdint>
#include <span>

namespace maxinfo::tabular {

/// ψ(x), the digamma function, for x > 0 (recurrence to x ≥ 10, then the asymptotic series).
double digamma(double x);

/// I(s'; θ) for θ ~ Dirichlet(a), a_i > 0: H(a/a0) − [ψ(a0 + 1) − Σ_i (a_i/a0) ψ(a_i + 1)].
double dirichlet_information_gain(std::span<const double> concentration);

/// The same gain for Dirichlet(prior + n) over num_outcomes outcomes when only the outcomes in
/// `counts` (distinct, positive) were observed: the other ones share the prior; O(|counts|).
double dirichlet_information_gain_sparse(std::span<const double> counts, double prior,
                                         std::int64_t num_outcomes);

/// ½ log(1 + 1/(κ + n)): a Gaussian reward's gain with prior precision κ after n samples.
double gaussian_reward_information_gain(double kappa, double n);

}  // namespace maxinfo::tabular
