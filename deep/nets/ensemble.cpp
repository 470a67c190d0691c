#include "maxinfo/deep/nets/ensemble.hpp"

#include <torch/autograd.h>
#include <torch/nn/init.h>

#include <Eigen/Core>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {

EnsembleImpl::EnsembleImpl(EnsembleOptions options, c10::Device device)
    : options_(std::move(options)) {
  const auto& o = options_;
  if (o.obs_dim <= 0 || o.act_dim <= 0 || o.members <= 0) {
    usage_fail("Ensemble: obs_dim, act_dim and members must be positive");
  }
  // One member is a single forward model (the curiosity bonus); its information gain is zero, so
  // the information-gain schema asks for two or more.
  if (!(o.noise_std > 0.0) || !(o.learning_rate > 0.0)) {
    usage_fail("Ensemble: noise_std and learning_rate must be positive");
  }
  std::vector<std::int64_t> widths{o.obs_dim + o.act_dim};
  widths.insert(widths.end(), o.hidden.begin(), o.hidden.end());
  widths.push_back(o.obs_dim + 1);
  for (std::int64_t w : widths) {
    if (w <= 0) usage_fail("Ensemble: every layer width must be positive");
  }
  const double gain = std::sqrt(2.0);
  for (std::size_t l = 0; l + 1 < widths.size(); ++l) {
    torch::Tensor w = torch::empty({o.members, widths[l], widths[l + 1]});
    {
      torch::NoGradGuard no_grad;
      // Each member gets its own orthogonal draw; the slice w[e] is a contiguous [in, out] view.
      for (std::int64_t e = 0; e < o.members; ++e) torch::nn::init::orthogonal_(w[e], gain);
    }
    weights_.push_back(register_parameter("w" + std::to_string(l), w));
    biases_.push_back(
        register_parameter("b" + std::to_string(l), torch::zeros({o.members, 1, widths[l + 1]})));
  }
  input_norm_ = register_module("input_normalizer", RunningNormalizer(widths.front(), o.std_floor));
  output_norm_ =
      register_module("output_normalizer", RunningNormalizer(widths.back(), o.std_floor));
  to(device);
  // After to(): register_parameter's tensors are moved in place, so the optimiser's references
  // stay valid either way, but building it last keeps that reasoning unnecessary.
  AdamSettings adam;
  adam.learning_rate = o.learning_rate;
  optimizer_ = std::make_unique<FusedAdam>(parameters(), adam);
}

EnsembleImpl::~EnsembleImpl() = default;

torch::Tensor EnsembleImpl::forward_normalized(const torch::Tensor& input) {
  if (!(input.dim() == 2 || (input.dim() == 3 && input.size(0) == options_.members))) {
    fail("Ensemble: input must be [B, in] or [E, B, in]");
  }
  torch::Tensor h = input;
  for (std::size_t l = 0; l < weights_.size(); ++l) {
    // One batched product per layer; a [B, in] input is read by every member without a copy.
    const bool hidden = l + 1 < weights_.size();
    h = batched_linear(h, weights_[l], biases_[l],
                       hidden ? nonlinearity(options_.activation) : Nonlinearity::none);
  }
  return h;
}

torch::Tensor EnsembleImpl::forward(const torch::Tensor& obs, const torch::Tensor& action) {
  return forward_normalized(input_norm_->normalize(torch::cat({obs, action}, -1)));
}

torch::Tensor EnsembleImpl::predict(const torch::Tensor& obs, const torch::Tensor& action) {
  return output_norm_->denormalize(forward(obs, action));
}

namespace {

// IG per row from float32 CPU predictions [E, B, D], and its gradient, in one pass each: torch's
// var over the leading (member) dimension is a strided reduction, and with log1p and mean it took
// ~600 µs on [5, 256, 18], more than the ensemble's 256-row forward products. Sums in double.
class InformationGainFunction : public torch::autograd::Function<InformationGainFunction> {
 public:
  // scale multiplies the sum over dimensions (1/D for the mean, ½ for the Gaussian channel).
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& pred,
                               double noise_var, double scale) {
    const torch::Tensor p = pred.contiguous();
    const std::int64_t e = p.size(0), b = p.size(1), d = p.size(2);
    torch::Tensor out = torch::empty({b}, p.options());
    const float* x = p.data_ptr<float>();
    float* y = out.data_ptr<float>();
    std::vector<double> mean(static_cast<std::size_t>(d)), var(static_cast<std::size_t>(d));
    // var/σ² for every (row, dim), then one vectorised log1p over all of them
    Eigen::ArrayXXf ratio(d, b);
    for (std::int64_t r = 0; r < b; ++r) {
      member_moments(x, e, b, d, r, mean, var);
      for (std::int64_t k = 0; k < d; ++k) ratio(k, r) = static_cast<float>(var[k] / noise_var);
    }
    Eigen::Map<Eigen::ArrayXf>(y, b) =
        (ratio.log1p().colwise().sum() * static_cast<float>(scale)).transpose();
    ctx->save_for_backward({p});
    ctx->saved_data["noise_var"] = noise_var;
    ctx->saved_data["scale"] = scale;
    return out;
  }

  // dIG_r/dμ_{m,r,k} = scale · (2/E)(μ_{m,r,k} − mean_{r,k}) / (σ² + var_{r,k}).
  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const torch::Tensor p = ctx->get_saved_variables()[0];
    const double noise_var = ctx->saved_data["noise_var"].toDouble();
    const double scale = ctx->saved_data["scale"].toDouble();
    const torch::Tensor g = grads[0].contiguous();
    const std::int64_t e = p.size(0), b = p.size(1), d = p.size(2);
    torch::Tensor gp = torch::empty_like(p);
    const float* x = p.data_ptr<float>();
    const float* gy = g.data_ptr<float>();
    float* gx = gp.data_ptr<float>();
    std::vector<double> mean(static_cast<std::size_t>(d)), var(static_cast<std::size_t>(d));
    for (std::int64_t r = 0; r < b; ++r) {
      member_moments(x, e, b, d, r, mean, var);
      const double c = gy[r] * scale * 2.0 / static_cast<double>(e);
      for (std::int64_t k = 0; k < d; ++k) var[k] = c / (noise_var + var[k]);
      for (std::int64_t m = 0; m < e; ++m) {
        const float* row = x + (m * b + r) * d;
        float* grow = gx + (m * b + r) * d;
        for (std::int64_t k = 0; k < d; ++k) {
          grow[k] = static_cast<float>(var[k] * (row[k] - mean[k]));
        }
      }
    }
    return {gp, torch::Tensor(), torch::Tensor()};
  }

 private:
  // Mean and population variance over the members of row r, per dimension.
  static void member_moments(const float* x, std::int64_t e, std::int64_t b, std::int64_t d,
                             std::int64_t r, std::vector<double>& mean, std::vector<double>& var) {
    std::fill(mean.begin(), mean.end(), 0.0);
    std::fill(var.begin(), var.end(), 0.0);
    for (std::int64_t m = 0; m < e; ++m) {
      const float* row = x + (m * b + r) * d;
      for (std::int64_t k = 0; k < d; ++k) mean[k] += row[k];
    }
    for (std::int64_t k = 0; k < d; ++k) mean[k] /= static_cast<double>(e);
    for (std::int64_t m = 0; m < e; ++m) {
      const float* row = x + (m * b + r) * d;
      for (std::int64_t k = 0; k < d; ++k) {
        const double dev = row[k] - mean[k];
        var[k] += dev * dev;
      }
    }
    for (std::int64_t k = 0; k < d; ++k) var[k] /= static_cast<double>(e);
  }
};

}  // namespace

torch::Tensor EnsembleImpl::information_gain_from_predictions(
    const torch::Tensor& predictions) const {
  const double noise_var = options_.noise_std * options_.noise_std;
  if (predictions.device().is_cpu() && predictions.scalar_type() == torch::kFloat &&
      predictions.dim() == 3) {
    const double per_dim = options_.aggregation == InfoGainAggregation::mean
                               ? 1.0 / static_cast<double>(predictions.size(2))
                               : 1.0;
    return InformationGainFunction::apply(predictions, noise_var,
                                          options_.half ? 0.5 * per_dim : per_dim);
  }
  const torch::Tensor epistemic_var = predictions.var(0, /*unbiased=*/false);
  torch::Tensor per_dim = torch::log1p(epistemic_var / noise_var);
  torch::Tensor ig =
      options_.aggregation == InfoGainAggregation::mean ? per_dim.mean(-1) : per_dim.sum(-1);
  return options_.half ? 0.5 * ig : ig;
}

namespace {

// The member forward over [x_grad; x_const] rows, whose backward propagates into x_grad only,
// through the saved pre-activations of those rows: autograd on one 2B-row product would run the
// backward over all 2B rows (half of it multiplying zeros) and could not be told otherwise.
class SplitRowsForward : public torch::autograd::Function<SplitRowsForward> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x_grad,
                               const torch::Tensor& x_const, const EnsembleImpl* ensemble) {
    const auto& w = ensemble->weights();
    const auto& b = ensemble->biases();
    const Nonlinearity act = nonlinearity(ensemble->options().activation);
    const std::int64_t rows = x_grad.size(0);
    torch::Tensor h = torch::cat({x_grad, x_const});  // [2B, in], shared by the members
    torch::autograd::variable_list saved;
    for (std::size_t l = 0; l < w.size(); ++l) {
      saved.push_back(w[l]);
      if (l + 1 < w.size()) {
        torch::Tensor z;
        h = batched_linear_forward(h, w[l], b[l], act, &z);
        saved.push_back(z.slice(1, 0, rows));  // pre-activation of the rows with a gradient
      } else {
        h = batched_linear_forward(h, w[l], b[l]);
      }
    }
    ctx->save_for_backward(saved);
    ctx->saved_data["rows"] = rows;
    ctx->saved_data["act"] = static_cast<std::int64_t>(act);
    return h;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grad_outputs) {
    const auto saved = ctx->get_saved_variables();
    const std::int64_t rows = ctx->saved_data["rows"].toInt();
    const auto act = static_cast<Nonlinearity>(ctx->saved_data["act"].toInt());
    torch::Tensor g = grad_outputs[0].slice(1, 0, rows);
    // saved = W_0, z_0, W_1, z_1, ..., W_{L-1}: walk it backwards
    for (std::size_t k = saved.size(); k-- > 0;) {
      const torch::Tensor& w = saved[k];
      // the first layer's input is shared by the members: its gradient sums over them
      g = batched_linear_input_grad(g, w, /*sum_members=*/k == 0);
      if (k == 0) break;
      const torch::Tensor& z = saved[--k];  // the pre-activation feeding W_k
      g = activation_backward(std::move(g), z, act);
    }
    return {g, torch::Tensor(), torch::Tensor()};
  }
};

}  // namespace

std::pair<torch::Tensor, torch::Tensor> EnsembleImpl::information_gain_pair(
    const torch::Tensor& obs, const torch::Tensor& action, const torch::Tensor& other_action) {
  const std::int64_t rows = obs.size(0);
  const torch::Tensor x = input_norm_->normalize(torch::cat({obs, action}, -1));
  torch::Tensor x_other;
  {
    torch::NoGradGuard no_grad;
    x_other = input_norm_->normalize(torch::cat({obs, other_action}, -1));
  }
  const torch::Tensor both =
      information_gain_from_predictions(SplitRowsForward::apply(x, x_other, this));
  return {both.slice(0, 0, rows), both.slice(0, rows).detach()};
}

torch::Tensor EnsembleImpl::information_gain(const torch::Tensor& obs,
                                             const torch::Tensor& action) {
  return information_gain_from_predictions(forward(obs, action));
}

torch::Tensor EnsembleImpl::train_step(const torch::Tensor& obs, const torch::Tensor& action,
                                       const torch::Tensor& next_obs, const torch::Tensor& reward) {
  return apply_train_step(train_gradient(obs, action, next_obs, reward));
}

EnsembleImpl::PendingStep EnsembleImpl::train_gradient(const torch::Tensor& obs,
                                                       const torch::Tensor& action,
                                                       const torch::Tensor& next_obs,
                                                       const torch::Tensor& reward) {
  const torch::Tensor input = torch::cat({obs, action}, -1).detach();
  const torch::Tensor reward_col = reward.dim() == 1 ? reward.unsqueeze(-1) : reward;
  const torch::Tensor target = torch::cat({next_obs - obs, reward_col}, -1).detach();
  PendingStep p{input_norm_->merged(input), output_norm_->merged(target), {}};
  const torch::Tensor pred = forward_normalized(input_norm_->normalize(input, p.input));
  const torch::Tensor loss =
      (pred - output_norm_->normalize(target, p.output).unsqueeze(0)).square().mean();
  optimizer_->zero_grad();
  loss.backward();
  p.loss = loss.detach();
  return p;
}

torch::Tensor EnsembleImpl::apply_train_step(const PendingStep& pending) {
  input_norm_->assign(pending.input);
  output_norm_->assign(pending.output);
  optimizer_->step();
  return pending.loss;
}

}  // namespace maxinfo::deep
