// The continuous mode: a GP policy's criterion maximised over the box [0,1]^d each step
// (DIRECT-L then an L-BFGS polish) instead of over a fixed arm set.
#pragma once

#include <cstdint>

#include "maxinfo/bandits/runner.hpp"

namespace maxinfo::bandits {

/// Runs one policy on one replicate of a continuous test-function problem. greedy, eps-greedy,
/// eps-maxinfo, gp-ucb, max-variance and gp-ts maximise μ, σ², μ + √β_t σ or a pathwise posterior
/// sample (random Fourier features, Wilson et al. 2020) over the box; boltzmann and
/// boltzmann-maxinfo sample from `continuous.candidates` fresh uniform points (a Boltzmann
/// distribution over a box has no closed-form sampler). GP-UCB's β_t uses |D| = candidates.
/// The recommendation (simple regret) is the observed point of largest posterior mean.
RunTrace run_continuous_policy(const BanditSettings& settings, const PolicySpec& spec,
                               const BanditInstance& instance, std::int64_t replicate);

}  // namespace maxinfo::bandits
