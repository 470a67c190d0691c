// Random network distillation (Burda et al. 2019, docs/theory.md §5): a fixed, randomly
// initialised target network g of the state, a predictor ĝ trained by MSE to match it on the
// states the agent reaches (the stored s'), and
//   u(s) = mean_k (ĝ_k(x̃) − g_k(x̃))² / σ_u,   x̃ = clip((s − μ_s) / σ_s, −5, 5),
// μ_s, σ_s the running statistics of the states seen and σ_u a running std of the error, as the
// paper normalises observations and intrinsic rewards (it divides by a running std of the
// intrinsic return; off-policy there is no single return stream, so the error's own is used). u
// depends on the state alone: in the critic target it is u(s'), the novelty of the state reached;
// its action gradient is zero, so under maxinfosac's dual rule β does not move (the same u for π
// and π̄). rnd-disagreement is the action-dependent variant of the official code.

#include <torch/torch.h>

#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/nets/fused_adam.hpp"
#include "maxinfo/deep/nets/mlp.hpp"

namespace maxinfo::deep {
namespace {

struct RndOptions {
  std::vector<std::int64_t> hidden{256, 256};  // target and predictor hidden widths (ReLU)
  std::int64_t embedding = 64;                 // output width k of both networks
  double learning_rate = 3e-4;                 // Adam step size of the predictor
};

// The networks and statistics, one module so a checkpoint holds them all.
class RndNetsImpl : public torch::nn::Module {
 public:
  RndNetsImpl(std::int64_t obs_dim, const RndOptions& o, c10::Device device) {
    const MlpOptions shape{.in = obs_dim, .hidden = o.hidden, .out = o.embedding};
    target = register_module("target", Mlp(shape, device));
    predictor = register_module("predictor", Mlp(shape, device));
    freeze_parameters(*target);
    obs_stats = register_module("obs_stats", RunningNormalizer(obs_dim, 1e-3, 1e6, device));
    error_stats = register_module("error_stats", RunningNormalizer(1, 1e-3, 1e6, device));
  }
  Mlp target{nullptr}, predictor{nullptr};
  RunningNormalizer obs_stats{nullptr}, error_stats{nullptr};
};
TORCH_MODULE(RndNets);

class RndBonus : public ModuleBonus {
 public:
  RndBonus(std::int64_t obs_dim, const RndOptions& o, c10::Device device, std::uint64_t seed) {
    torch::manual_seed(seed);
    nets_ = RndNets(obs_dim, o, device);
    module_ = nets_.ptr();
    optimizer_ = std::make_unique<FusedAdam>(nets_->predictor->parameters(),
                                             AdamSettings{.learning_rate = o.learning_rate});
    normalizers_ = {nets_->obs_stats, nets_->error_stats};
  }

  // The state's u; no gradient (u does not depend on the action).
  torch::Tensor value(const torch::Tensor& obs, const torch::Tensor&) override {
    torch::NoGradGuard no_grad;
    const torch::Tensor scale = nets_->error_stats->stddev().to(obs.scalar_type());
    return error(clipped(nets_->obs_stats->normalize(obs))) / scale;
  }

  // The transition's u is that of the state it reached.
  torch::Tensor transition_value(const TransitionBatch& batch) override {
    return value(batch.next_obs, batch.action);
  }

  BonusStep gradient(const TransitionBatch& batch) override {
    const torch::Tensor s = batch.next_obs.detach();
    BonusStep step;
    step.stats.push_back(nets_->obs_stats->merged(s));
    const torch::Tensor e = error(clipped(nets_->obs_stats->normalize(s, step.stats[0])));
    const torch::Tensor loss = e.mean();
    optimizer_->zero_grad();
    loss.backward();
    step.stats.push_back(nets_->error_stats->merged(e.detach().unsqueeze(-1)));
    step.loss = loss.detach();
    return step;
  }

 private:
  // Burda et al.'s clip of the whitened state.
  static torch::Tensor clipped(const torch::Tensor& x) { return x.clamp(-5.0, 5.0); }

  // mean_k (ĝ_k − g_k)² per row; the target carries no gradient.
  torch::Tensor error(const torch::Tensor& x) {
    torch::Tensor target;
    {
      torch::NoGradGuard no_grad;
      target = nets_->target->forward(x);
    }
    return (nets_->predictor->forward(x) - target).square().mean(-1);
  }

  RndNets nets_{nullptr};
};

const core::OptionSchema<RndOptions>& rnd_options() {
  static const core::OptionSchema<RndOptions> schema = [] {
    core::OptionSchema<RndOptions> s;
    s.positive_integers("rnd.hidden", &RndOptions::hidden, "[256, 256]",
                        "hidden widths of rnd's target and predictor (ReLU)",
                        "a list of positive layer widths, e.g. [256, 256]")
        .integer("rnd.embedding", &RndOptions::embedding, "64",
                 "output width of rnd's target and predictor", 1)
        .positive("rnd.learning_rate", &RndOptions::learning_rate, "0.0003",
                  "Adam step size of rnd's predictor");
    return s;
  }();
  return schema;
}

}  // namespace

BonusEntry rnd_entry() {
  return {.info = {.name = "rnd",
                   .description = "random network distillation: a predictor's error on a fixed "
                                  "random network of the state reached, over a running std",
                   .value_column = "rnd_error",
                   .loss_column = "predictor_mse"},
          .options = rnd_options().docs(),
          .parse = [](const YAML::Node& agent) -> BonusMaker {
            const RndOptions o = rnd_options().parse(agent, "agent");
            return [o](std::int64_t obs_dim, std::int64_t, c10::Device device,
                       std::uint64_t seed) -> std::unique_ptr<BonusModel> {
              return std::make_unique<RndBonus>(obs_dim, o, device, seed);
            };
          }};
}

}  // namespace maxinfo::deep
