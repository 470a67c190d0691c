// The official code's "RND" (MaxRND, maxrnd_sac.py; docs/theory.md §5), which is not textbook
// RND: a fixed random network g of the whitened state-action x̃ = (x − μ_x) / σ_x, x = [s, a]
// (tanh, Xavier-uniform with gain √2, one output by default, never trained), E predictor heads
// trained by MSE on g's whitened output, and
//   u(s, a) = mean_k std_e(ĝ_{e,k}(x̃)),
// the heads' spread (the unbiased std, torch.std's, as the official code), not their error. It
// depends on the action, so β's dual rule applies as for the information gain. The official code
// refreshes the statistics once per environment step from a batch of its own; here the training
// batch updates them.

#include <torch/torch.h>

#include <cmath>

#include "maxinfo/deep/agents/bonus.hpp"
#include "maxinfo/deep/nets/fused_adam.hpp"

namespace maxinfo::deep {
namespace {

struct RndDisagreementOptions {
  std::int64_t members = 5;                         // predictor heads E
  std::vector<std::int64_t> hidden{256, 256};       // predictor hidden widths (ReLU)
  std::vector<std::int64_t> target_hidden{32, 32};  // target hidden widths (tanh)
  std::int64_t embedding = 1;                       // output width k of target and heads
  double learning_rate = 3e-4;                      // Adam step size of the heads
};

// E independent MLPs evaluated at once: layer l's weights are one [E, in, out] tensor.
class HeadsImpl : public torch::nn::Module {
 public:
  HeadsImpl(std::int64_t members, std::int64_t in, const std::vector<std::int64_t>& hidden,
            std::int64_t out, bool tanh, c10::Device device)
      : tanh_(tanh) {
    std::vector<std::int64_t> widths{in};
    widths.insert(widths.end(), hidden.begin(), hidden.end());
    widths.push_back(out);
    for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
      torch::Tensor w = torch::empty({members, widths[l], widths[l + 1]});
      for (std::int64_t e = 0; e < members; ++e)
        torch::nn::init::xavier_uniform_(w[e], std::sqrt(2.0));
      weights_.push_back(register_parameter("w" + std::to_string(l), w.to(device)));
      biases_.push_back(register_parameter("b" + std::to_string(l),
                                           torch::zeros({members, 1, widths[l + 1]}, device)));
    }
  }
  // [B, in] -> [E, B, out].
  torch::Tensor forward(const torch::Tensor& x) {
    torch::Tensor h = x;
    for (std::size_t l = 0; l < weights_.size(); ++l) {
      h = torch::matmul(h, weights_[l]) + biases_[l];
      if (l + 1 < weights_.size()) h = tanh_ ? torch::tanh(h) : torch::relu(h);
    }
    return h;
  }

 private:
  bool tanh_;
  std::vector<torch::Tensor> weights_, biases_;
};
TORCH_MODULE(Heads);

class RndDisagreementNetsImpl : public torch::nn::Module {
 public:
  RndDisagreementNetsImpl(std::int64_t in, const RndDisagreementOptions& o, c10::Device device) {
    target = register_module("target", Heads(1, in, o.target_hidden, o.embedding, true, device));
    for (auto& p : target->parameters()) p.set_requires_grad(false);
    heads = register_module("heads", Heads(o.members, in, o.hidden, o.embedding, false, device));
    input_stats = register_module("input_stats", RunningNormalizer(in, 1e-3, 1e6, device));
    output_stats =
        register_module("output_stats", RunningNormalizer(o.embedding, 1e-3, 1e6, device));
  }
  Heads target{nullptr}, heads{nullptr};
  RunningNormalizer input_stats{nullptr}, output_stats{nullptr};
};
TORCH_MODULE(RndDisagreementNets);

class RndDisagreementBonus : public ModuleBonus {
 public:
  RndDisagreementBonus(std::int64_t in, const RndDisagreementOptions& o, c10::Device device,
                       std::uint64_t seed) {
    torch::manual_seed(seed);
    nets_ = RndDisagreementNets(in, o, device);
    module_ = nets_.ptr();
    optimizer_ = std::make_unique<FusedAdam>(nets_->heads->parameters(),
                                             AdamSettings{.learning_rate = o.learning_rate});
    normalizers_ = {nets_->input_stats, nets_->output_stats};
  }

  torch::Tensor value(const torch::Tensor& obs, const torch::Tensor& action) override {
    const torch::Tensor x = nets_->input_stats->normalize(torch::cat({obs, action}, -1));
    return nets_->heads->forward(x).std(0, /*unbiased=*/true).mean(-1);
  }

  BonusStep gradient(const TransitionBatch& batch) override {
    const torch::Tensor x = torch::cat({batch.obs, batch.action}, -1).detach();
    BonusStep step;
    step.stats.push_back(nets_->input_stats->merged(x));
    const torch::Tensor xn = nets_->input_stats->normalize(x, step.stats[0]);
    torch::Tensor label;
    {
      torch::NoGradGuard no_grad;
      label = nets_->target->forward(xn)[0];
    }
    step.stats.push_back(nets_->output_stats->merged(label));
    const torch::Tensor y = nets_->output_stats->normalize(label, step.stats[1]);
    const torch::Tensor loss = (nets_->heads->forward(xn) - y.unsqueeze(0)).square().mean();
    optimizer_->zero_grad();
    loss.backward();
    step.loss = loss.detach();
    return step;
  }

 private:
  RndDisagreementNets nets_{nullptr};
};

const core::OptionSchema<RndDisagreementOptions>& rnd_disagreement_options() {
  using O = RndDisagreementOptions;
  static const core::OptionSchema<O> schema = [] {
    core::OptionSchema<O> s;
    s.integer("rnd_disagreement.members", &O::members, "5", "rnd-disagreement's predictor heads", 2)
        .positive_integers("rnd_disagreement.hidden", &O::hidden, "[256, 256]",
                           "hidden widths of rnd-disagreement's heads (ReLU)",
                           "a list of positive layer widths, e.g. [256, 256]")
        .positive_integers("rnd_disagreement.target_hidden", &O::target_hidden, "[32, 32]",
                           "hidden widths of rnd-disagreement's fixed target (tanh)",
                           "a list of positive layer widths, e.g. [32, 32]")
        .integer("rnd_disagreement.embedding", &O::embedding, "1",
                 "output width of rnd-disagreement's target and heads", 1)
        .positive("rnd_disagreement.learning_rate", &O::learning_rate, "0.0003",
                  "Adam step size of rnd-disagreement's heads");
    return s;
  }();
  return schema;
}

}  // namespace

BonusEntry rnd_disagreement_entry() {
  return {.info = {.name = "rnd-disagreement",
                   .description = "the official code's RND (MaxRND): the std of E predictor heads "
                                  "of a fixed random network of [s, a]",
                   .value_column = "rnd_disagreement",
                   .loss_column = "predictor_mse"},
          .options = rnd_disagreement_options().docs(),
          .parse = [](const YAML::Node& agent) -> BonusMaker {
            const RndDisagreementOptions o = rnd_disagreement_options().parse(agent, "agent");
            return [o](std::int64_t obs_dim, std::int64_t act_dim, c10::Device device,
                       std::uint64_t seed) -> std::unique_ptr<BonusModel> {
              return std::make_unique<RndDisagreementBonus>(obs_dim + act_dim, o, device, seed);
            };
          }};
}

}  // namespace maxinfo::deep
