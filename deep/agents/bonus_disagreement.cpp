// The disagreement bonus (Pathak et al. 2019; the official torch code's DisagreementIntrinsicReward
// without the entropy form, docs/theory.md §5): u(s, a) = agg_d std_e(μ_{e,d}(s, a)), the
// dynamics ensemble's epistemic standard deviation per normalised output dimension (population
// std over the E members, as the information gain's variance), combined over the obs_dim + 1
// outputs by their mean, sum or max. Trained exactly as the information-gain ensemble.

#include <torch/torch.h>

#include "maxinfo/core/options.hpp"
#include "maxinfo/deep/agents/ensemble_bonus.hpp"

namespace maxinfo::deep {
namespace {

// How the per-dimension standard deviations are combined.
enum class Combine { mean, sum, max };

struct DisagreementOptions {
  EnsembleOptions ensemble;
  Combine combine = Combine::mean;
};

class DisagreementBonus : public EnsembleBonus {
 public:
  DisagreementBonus(const DisagreementOptions& o, c10::Device device, std::uint64_t seed)
      : EnsembleBonus(o.ensemble, device, seed), combine_(o.combine) {}

  torch::Tensor value(const torch::Tensor& obs, const torch::Tensor& action) override {
    // The variance's floor keeps sqrt's gradient finite where the members agree exactly.
    const torch::Tensor stddev =
        ensemble_->forward(obs, action).var(0, /*unbiased=*/false).clamp_min(1e-12).sqrt();
    switch (combine_) {
      case Combine::sum:
        return stddev.sum(-1);
      case Combine::max:
        return std::get<0>(stddev.max(-1));
      case Combine::mean:
        break;
    }
    return stddev.mean(-1);
  }

  // Two passes (the 2B-row pass is information-gain's alone).
  std::pair<torch::Tensor, torch::Tensor> value_pair(const torch::Tensor& obs,
                                                     const torch::Tensor& action,
                                                     const torch::Tensor& other) override {
    return BonusModel::value_pair(obs, action, other);
  }

 private:
  Combine combine_;
};

const core::OptionSchema<DisagreementOptions>& disagreement_options() {
  static const core::OptionSchema<DisagreementOptions> schema = [] {
    core::OptionSchema<DisagreementOptions> s;
    s.include(ensemble_options(), &DisagreementOptions::ensemble)
        .option({.key = "disagreement.aggregate",
                 .accepts = "mean, sum or max",
                 .default_yaml = "mean",
                 .doc = "how disagreement combines the per-output standard deviations"},
                [](const core::OptionsReader& r, const std::string& k, DisagreementOptions& o) {
                  const std::string v = r.text(k);
                  if (v == "mean")
                    o.combine = Combine::mean;
                  else if (v == "sum")
                    o.combine = Combine::sum;
                  else if (v == "max")
                    o.combine = Combine::max;
                  else
                    r.refuse(k, "mean, sum or max");
                });
    return s;
  }();
  return schema;
}

}  // namespace

BonusEntry disagreement_entry() {
  return {.info = {.name = "disagreement",
                   .description = "the dynamics ensemble's epistemic std agg_d std_e(mu_e,d), "
                                  "agg the mean, sum or max over outputs",
                   .value_column = "disagreement",
                   .loss_column = "ensemble_mse"},
          .options = disagreement_options().docs(),
          .parse = [](const YAML::Node& agent) -> BonusMaker {
            const DisagreementOptions o = disagreement_options().parse(agent, "agent");
            return [o](std::int64_t obs_dim, std::int64_t act_dim, c10::Device device,
                       std::uint64_t seed) -> std::unique_ptr<BonusModel> {
              DisagreementOptions sized = o;
              sized.ensemble.obs_dim = obs_dim;
              sized.ensemble.act_dim = act_dim;
              return std::make_unique<DisagreementBonus>(sized, device, seed);
            };
          }};
}

}  // namespace maxinfo::deep
