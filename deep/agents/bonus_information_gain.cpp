// The information-gain bonus (MaxInfoRL's, docs/theory.md §5): u(s, a) = IG(s, a), the batched
// dynamics ensemble's estimate agg_d log(1 + Var_e(μ_{e,d}) / σ_n²) (deep/nets/ensemble.hpp),
// differentiable in a; the π and π̄ values of β's dual step come from one 2B-row pass.

#include <torch/torch.h>

#include "maxinfo/deep/agents/ensemble_bonus.hpp"

namespace maxinfo::deep {

const core::OptionSchema<EnsembleOptions>& ensemble_options() {
  static const core::OptionSchema<EnsembleOptions> schema = [] {
    core::OptionSchema<EnsembleOptions> s;
    s.integer("ensemble.members", &EnsembleOptions::members, "5",
              "dynamics models E; the information gain is their disagreement", 2)
        .positive_integers("ensemble.hidden", &EnsembleOptions::hidden, "[256, 256]",
                           "hidden widths of every member (SiLU)",
                           "a list of positive layer widths, e.g. [256, 256]")
        .positive("ensemble.learning_rate", &EnsembleOptions::learning_rate, "0.0003",
                  "Adam step size of the ensemble")
        .positive("ensemble.noise_std", &EnsembleOptions::noise_std, "0.001",
                  "observation noise sigma_n of the gain, in normalised output units");
    return s;
  }();
  return schema;
}

namespace {

BonusInfo information_gain_info() {
  return {.name = "information-gain",
          .description =
              "the dynamics ensemble's information gain "
              "mean_d log(1 + Var_e(mu_e,d) / sigma_n^2) (MaxInfoRL's)",
          .value_column = "info_gain",
          .loss_column = "ensemble_mse"};
}

}  // namespace

BonusSpec information_gain_bonus(EnsembleOptions ensemble) {
  return {information_gain_info(), ensemble_maker<EnsembleBonus>(std::move(ensemble))};
}

BonusEntry information_gain_entry() {
  return {.info = information_gain_info(),
          .options = ensemble_options().docs(),
          .parse = [](const YAML::Node& agent) {
            return ensemble_maker<EnsembleBonus>(ensemble_options().parse(agent, "agent"));
          }};
}

}  // namespace maxinfo::deep
