#include "maxinfo/deep/nets/tanh_gaussian_actor.hpp"

#include <torch/autograd.h>
#include <torch/nn/init.h>

#include <Eigen/Core>

#include <cmath>
#include <numbers>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {

torch::Tensor tanh_gaussian_log_prob(const torch::Tensor& mean, const torch::Tensor& log_std,
                                     const torch::Tensor& pre_tanh) {
  const double half_log_two_pi = 0.5 * std::log(2.0 * std::numbers::pi);
  const torch::Tensor z = (pre_tanh - mean) * torch::exp(-log_std);
  const torch::Tensor gaussian = -0.5 * z * z - log_std - half_log_two_pi;
  const torch::Tensor log_det =
      2.0 * (std::numbers::ln2 - pre_tanh - torch::softplus(-2.0 * pre_tanh));
  return (gaussian - log_det).sum(-1);
}

torch::Tensor tanh_gaussian_log_prob_of_action(const torch::Tensor& mean,
                                               const torch::Tensor& log_std,
                                               const torch::Tensor& action) {
  // atanh(±1) is infinite; clamping keeps stored replay actions (clipped to [-1, 1]) usable.
  const torch::Tensor a = torch::clamp(action, -1.0 + 1e-6, 1.0 - 1e-6);
  return tanh_gaussian_log_prob(mean, log_std, torch::atanh(a));
}

namespace {

// One reparameterised tanh-Gaussian draw and its log-density, as one autograd node: with
// ls = clamp(raw, lo, hi), u = mean + exp(ls)·eps, the outputs are tanh(u) and
// Σ_j [−½eps² − ls − ½log 2π − log(1 − tanh²u)], the values tanh_gaussian_log_prob gives
// (its z = (u − mean)/σ is eps exactly, up to rounding). The backward is the closed form of
// autograd's on that expression: du = ga(1 − a²) + 2a·gl, dmean = du,
// draw = (du·σ·eps − gl)·[lo ≤ raw ≤ hi]. On [256, 6] this replaces about twenty tensor
// operations forward and thirty backward.
class TanhGaussianDraw : public torch::autograd::Function<TanhGaussianDraw> {
 public:
  static torch::autograd::variable_list forward(torch::autograd::AutogradContext* ctx,
                                                const torch::Tensor& mean,
                                                const torch::Tensor& raw_log_std,
                                                const torch::Tensor& eps) {
    const torch::Tensor m = mean.contiguous(), r = raw_log_std.contiguous(), e = eps.contiguous();
    const std::int64_t rows = m.size(0), dims = m.size(1), n = m.numel();
    torch::Tensor action = torch::empty_like(m);
    torch::Tensor log_prob = torch::empty({rows}, m.options());
    const Eigen::Map<const Eigen::ArrayXf> mu(m.data_ptr<float>(), n), raw(r.data_ptr<float>(), n),
        ep(e.data_ptr<float>(), n);
    Eigen::Map<Eigen::ArrayXf> a(action.data_ptr<float>(), n);
    const Eigen::ArrayXf ls = raw.max(kLo).min(kHi);
    const Eigen::ArrayXf u = mu + ls.exp() * ep;
    a = u.tanh();
    // log(1 − tanh²u) = 2(log 2 − u − softplus(−2u)), softplus(x) = max(x, 0) + log1p(e^{−|x|})
    const Eigen::ArrayXf x = -2.0f * u;
    const Eigen::ArrayXf log_det = 2.0f * (static_cast<float>(std::numbers::ln2) - u -
                                           (x.max(0.0f) + (-x.abs()).exp().log1p()));
    const float half_log_two_pi = static_cast<float>(0.5 * std::log(2.0 * std::numbers::pi));
    const Eigen::ArrayXf per_dim = -0.5f * ep.square() - ls - half_log_two_pi - log_det;
    Eigen::Map<Eigen::ArrayXf>(log_prob.data_ptr<float>(), rows) =
        Eigen::Map<const Eigen::ArrayXXf>(per_dim.data(), dims, rows).colwise().sum().transpose();
    ctx->save_for_backward({action, r, e});
    return {action, log_prob};
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor& action = saved[0];
    const torch::Tensor& r = saved[1];
    const torch::Tensor& e = saved[2];
    const std::int64_t rows = action.size(0), dims = action.size(1), n = action.numel();
    const torch::Tensor ga = grads[0].contiguous(), gl = grads[1].contiguous();
    torch::Tensor g_mean = torch::empty_like(action), g_raw = torch::empty_like(action);
    const Eigen::Map<const Eigen::ArrayXf> a(action.data_ptr<float>(), n),
        raw(r.data_ptr<float>(), n), ep(e.data_ptr<float>(), n), gaa(ga.data_ptr<float>(), n);
    const Eigen::Map<const Eigen::ArrayXf> glr(gl.data_ptr<float>(), rows);
    // gl per row, repeated over the row's dims
    Eigen::ArrayXXf gl_dims(dims, rows);
    gl_dims.rowwise() = glr.transpose();
    const Eigen::Map<const Eigen::ArrayXf> gld(gl_dims.data(), n);
    Eigen::Map<Eigen::ArrayXf> gm(g_mean.data_ptr<float>(), n), gr(g_raw.data_ptr<float>(), n);
    gm = gaa * (1.0f - a.square()) + 2.0f * a * gld;
    const Eigen::ArrayXf sigma = raw.max(kLo).min(kHi).exp();
    gr = ((raw >= kLo) && (raw <= kHi)).select(gm * sigma * ep - gld, 0.0f);
    return {g_mean, g_raw, torch::Tensor()};
  }

 private:
  static constexpr float kLo = static_cast<float>(TanhGaussianActorImpl::kLogStdMin);
  static constexpr float kHi = static_cast<float>(TanhGaussianActorImpl::kLogStdMax);
};

}  // namespace

ActorSample tanh_gaussian_draw(const torch::Tensor& mean, const torch::Tensor& raw_log_std,
                               const torch::Tensor& eps) {
  if (mean.device().is_cpu() && mean.scalar_type() == torch::kFloat && mean.dim() == 2 &&
      raw_log_std.sizes() == mean.sizes() && eps.sizes() == mean.sizes() &&
      raw_log_std.scalar_type() == torch::kFloat && eps.scalar_type() == torch::kFloat) {
    const auto out = TanhGaussianDraw::apply(mean, raw_log_std, eps);
    return {out[0], out[1]};
  }
  const torch::Tensor log_std = torch::clamp(raw_log_std, TanhGaussianActorImpl::kLogStdMin,
                                             TanhGaussianActorImpl::kLogStdMax);
  const torch::Tensor u = mean + torch::exp(log_std) * eps;
  return {torch::tanh(u), tanh_gaussian_log_prob(mean, log_std, u)};
}

TanhGaussianActorImpl::TanhGaussianActorImpl(ActorOptions options, c10::Device device)
    : options_(std::move(options)) {
  if (options_.hidden.empty()) usage_fail("TanhGaussianActor: needs at least one hidden layer");
  if (options_.obs_dim <= 0 || options_.act_dim <= 0) {
    usage_fail("TanhGaussianActor: obs_dim and act_dim must be positive");
  }
  MlpOptions trunk;
  trunk.in = options_.obs_dim;
  trunk.hidden.assign(options_.hidden.begin(), options_.hidden.end() - 1);
  trunk.out = options_.hidden.back();
  trunk.activation = options_.activation;
  trunk.activate_output = true;
  trunk.output_gain = std::sqrt(2.0);
  trunk_ = register_module("trunk", Mlp(trunk));
  const auto head = torch::nn::LinearOptions(options_.hidden.back(), options_.act_dim);
  mean_head_ = register_module("mean", torch::nn::Linear(head));
  log_std_head_ = register_module("log_std", torch::nn::Linear(head));
  {
    // jaxrl initialises both heads orthogonally with gain 1 (final_fc_init_scale).
    torch::NoGradGuard no_grad;
    for (auto* h : {&mean_head_, &log_std_head_}) {
      torch::nn::init::orthogonal_((*h)->weight, 1.0);
      torch::nn::init::zeros_((*h)->bias);
    }
  }
  to(device);
}

std::pair<torch::Tensor, torch::Tensor> TanhGaussianActorImpl::forward(const torch::Tensor& obs) {
  const torch::Tensor h = trunk_->forward(obs);
  return {
      linear(h, mean_head_->weight, mean_head_->bias),
      torch::clamp(linear(h, log_std_head_->weight, log_std_head_->bias), kLogStdMin, kLogStdMax)};
}

ActorSample TanhGaussianActorImpl::sample(const torch::Tensor& obs,
                                          c10::optional<at::Generator> generator) {
  const torch::Tensor h = trunk_->forward(obs);
  const torch::Tensor mean = linear(h, mean_head_->weight, mean_head_->bias);
  const torch::Tensor raw_log_std = linear(h, log_std_head_->weight, log_std_head_->bias);
  const torch::Tensor eps = at::randn(mean.sizes(), std::move(generator), mean.options());
  return tanh_gaussian_draw(mean, raw_log_std, eps);
}

torch::Tensor TanhGaussianActorImpl::deterministic_action(const torch::Tensor& obs) {
  return torch::tanh(forward(obs).first);
}

torch::Tensor TanhGaussianActorImpl::log_prob(const torch::Tensor& obs,
                                              const torch::Tensor& action) {
  auto [mean, log_std] = forward(obs);
  return tanh_gaussian_log_prob_of_action(mean, log_std, action);
}

TanhGaussianActor make_target(const TanhGaussianActor& actor) {
  TanhGaussianActor target(actor->options(), device_of(*actor));
  hard_update(*target, *actor);
  freeze_parameters(*target);
  return target;
}

}  // namespace maxinfo::deep
