// The curiosity bonus (Pathak et al. 2017, on states; the official torch code's
// CuriosityIntrinsicReward, docs/theory.md §5): one learned forward model f(s, a) of
// [s' − s, r] in normalised units, and u(s, a, s', r) = mean_d (f_d(s, a) − ỹ_d)², its squared
// error on the observed transition (ỹ the normalised target under the model's output
// statistics). u needs s' and r, so it exists on stored transitions only.

#include <torch/torch.h>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/agents/ensemble_bonus.hpp"

namespace maxinfo::deep {
namespace {

// The forward model: a one-member Ensemble (so it trains and checkpoints as the ensemble does).
class CuriosityBonus : public EnsembleBonus {
 public:
  using EnsembleBonus::EnsembleBonus;

  torch::Tensor value(const torch::Tensor&, const torch::Tensor&) override {
    fail("the curiosity bonus is defined on stored transitions only (BonusInfo.transition)");
  }

  torch::Tensor transition_value(const TransitionBatch& batch) override {
    torch::NoGradGuard no_grad;
    const torch::Tensor reward =
        batch.reward.dim() == 1 ? batch.reward.unsqueeze(-1) : batch.reward;
    const torch::Tensor target = ensemble_->output_normalizer()->normalize(
        torch::cat({batch.next_obs - batch.obs, reward}, -1));
    return (ensemble_->forward(batch.obs, batch.action)[0] - target).square().mean(-1);
  }
};

const core::OptionSchema<EnsembleOptions>& curiosity_options() {
  static const core::OptionSchema<EnsembleOptions> schema = [] {
    core::OptionSchema<EnsembleOptions> s;
    s.positive_integers("curiosity.hidden", &EnsembleOptions::hidden, "[256, 256]",
                        "hidden widths of curiosity's forward model (SiLU)",
                        "a list of positive layer widths, e.g. [256, 256]")
        .positive("curiosity.learning_rate", &EnsembleOptions::learning_rate, "0.0003",
                  "Adam step size of curiosity's forward model");
    return s;
  }();
  return schema;
}

}  // namespace

BonusEntry curiosity_entry() {
  return {.info = {.name = "curiosity",
                   .description = "a forward model's squared error on the observed [s' - s, r]",
                   .transition = true,
                   .value_column = "curiosity",
                   .loss_column = "forward_mse"},
          .options = curiosity_options().docs(),
          .parse = [](const YAML::Node& agent) -> BonusMaker {
            EnsembleOptions o = curiosity_options().parse(agent, "agent");
            o.members = 1;
            return ensemble_maker<CuriosityBonus>(o);
          }};
}

}  // namespace maxinfo::deep
