#include "maxinfo/deep/nets/gemm.hpp"

#include <dlfcn.h>

#include <Eigen/Core>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

namespace {

// oneDNN's row-major sgemm and the OpenMP calls that pin it to one thread, looked up once. They
// are all in the process when libtorch is (libdnnl.so.2 and libgomp.so.1 are its dependencies on
// Debian); looking them up keeps the build independent of oneDNN's headers, which Debian does not
// ship with libtorch-dev.
struct OneDnn {
  using Sgemm = int (*)(char, char, std::int64_t, std::int64_t, std::int64_t, float, const float*,
                        std::int64_t, const float*, std::int64_t, float, float*, std::int64_t);
  Sgemm sgemm = nullptr;
  int (*omp_get_max_threads)() = nullptr;
  void (*omp_set_num_threads)(int) = nullptr;
  bool ok() const { return sgemm && omp_get_max_threads && omp_set_num_threads; }
};

const OneDnn& onednn() {
  static const OneDnn lib = [] {
    OneDnn o;
    o.sgemm = reinterpret_cast<OneDnn::Sgemm>(dlsym(RTLD_DEFAULT, "dnnl_sgemm"));
    o.omp_get_max_threads = reinterpret_cast<int (*)()>(dlsym(RTLD_DEFAULT, "omp_get_max_threads"));
    o.omp_set_num_threads =
        reinterpret_cast<void (*)(int)>(dlsym(RTLD_DEFAULT, "omp_set_num_threads"));
    return o;
  }();
  return lib;
}

std::atomic<bool>& enabled_flag() {
  static std::atomic<bool> on{sgemm_default_is_onednn()};
  return on;
}

// oneDNN on one thread: its OpenMP team follows the calling thread's omp_get_max_threads, which is
// 2 in any thread libtorch has not configured, and a product split over two threads may sum in
// another order. Setting the count is a store into the thread's OpenMP state, so pinning it per
// call costs nothing measurable.
void onednn_sgemm(bool trans_a, bool trans_b, std::int64_t m, std::int64_t n, std::int64_t k,
                  float alpha, const float* a, std::int64_t lda, const float* b, std::int64_t ldb,
                  float beta, float* c, std::int64_t ldc) {
  const OneDnn& o = onednn();
  const int threads = o.omp_get_max_threads();
  if (threads != 1) o.omp_set_num_threads(1);
  const int status = o.sgemm(trans_a ? 'T' : 'N', trans_b ? 'T' : 'N', m, n, k, alpha, a, lda, b,
                             ldb, beta, c, ldc);
  if (threads != 1) o.omp_set_num_threads(threads);
  if (status != 0) {
    fail("dnnl_sgemm failed with status " + std::to_string(status) + " (m = " + std::to_string(m) +
         ", n = " + std::to_string(n) + ", k = " + std::to_string(k) + ")");
  }
}

// True when t's products go to oneDNN: CPU float32 with oneDNN present and enabled.
bool fast(const torch::Tensor& t) {
  return t.device().is_cpu() && t.scalar_type() == torch::kFloat &&
         enabled_flag().load(std::memory_order_relaxed);
}

const float* cptr(const torch::Tensor& t) {
  return t.data_ptr<float>();
}
float* ptr(torch::Tensor& t) {
  return t.data_ptr<float>();
}

// z ← z + b row by row over a contiguous [rows, out] block, then y = act(z) (y is z itself unless
// act is SiLU, whose backward needs z). Eigen's vectorised exp: one pass instead of torch's two
// (bias, then activation) and no autograd node of its own.
void bias_activation(float* z, float* y, const float* b, std::int64_t rows, std::int64_t out,
                     Nonlinearity act) {
  Eigen::Map<Eigen::ArrayXXf> zm(z, out, rows);
  const Eigen::Map<const Eigen::ArrayXf> bias(b, out);
  switch (act) {
    case Nonlinearity::none:
      zm.colwise() += bias;
      break;
    case Nonlinearity::relu:
      for (std::int64_t r = 0; r < rows; ++r) zm.col(r) = (zm.col(r) + bias).max(0.0f);
      break;
    case Nonlinearity::silu: {
      zm.colwise() += bias;
      Eigen::Map<Eigen::ArrayXXf> ym(y, out, rows);
      ym = zm / (1.0f + (-zm).exp());
      break;
    }
  }
}

// o[i] = t[i] > 0 ? g[i] : 0 without a branch per element. The signs of a layer's outputs are
// random, so the branch Eigen's select compiles to mispredicted on about half of them: it took a
// quarter of REDQ's update (perf, docs/performance.md). GCC/Clang vector extensions as wide as
// the target's registers (wider ones are split element by element) compile to SSE2 or AVX
// compares and masks. o may be g.
void relu_backward(const float* g, const float* t, float* o, std::int64_t n) {
#ifdef __AVX__
  constexpr int kBytes = 32;
#else
  constexpr int kBytes = 16;
#endif
  using Lanes = float __attribute__((vector_size(kBytes)));
  using Mask = std::int32_t __attribute__((vector_size(kBytes)));
  constexpr std::int64_t kLanes = sizeof(Lanes) / sizeof(float);
  std::int64_t i = 0;
  for (; i + kLanes <= n; i += kLanes) {
    Lanes gv, tv;
    std::memcpy(&gv, g + i, sizeof gv);
    std::memcpy(&tv, t + i, sizeof tv);
    const Mask keep = tv > 0.0f;  // all ones where t > 0
    const Lanes ov = reinterpret_cast<Lanes>(reinterpret_cast<Mask>(gv) & keep);
    std::memcpy(o + i, &ov, sizeof ov);
  }
  for (; i < n; ++i) o[i] = t[i] > 0.0f ? g[i] : 0.0f;
}

// torch's own ops for the same thing (other devices and dtypes).
torch::Tensor torch_activation(const torch::Tensor& z, Nonlinearity act) {
  switch (act) {
    case Nonlinearity::relu:
      return torch::relu(z);
    case Nonlinearity::silu:
      return torch::silu(z);
    case Nonlinearity::none:
      break;
  }
  return z;
}

// [rows, out] = act(x·Wᵀ + b) for contiguous x [rows, in] and W [out, in]; *pre receives x·Wᵀ + b
// when act is SiLU.
torch::Tensor affine_rows(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b,
                          Nonlinearity act, torch::Tensor* pre) {
  if (!fast(x)) {
    const torch::Tensor z = torch::addmm(b, x, w.t());
    if (pre != nullptr) *pre = z;
    return torch_activation(z, act);
  }
  const std::int64_t rows = x.size(0), in = w.size(1), out = w.size(0);
  torch::Tensor z = torch::empty({rows, out}, x.options());
  onednn_sgemm(false, true, rows, out, in, 1.0f, cptr(x), in, cptr(w), in, 0.0f, ptr(z), out);
  torch::Tensor y = act == Nonlinearity::silu ? torch::empty_like(z) : z;
  const torch::Tensor bc = b.contiguous();
  bias_activation(ptr(z), ptr(y), cptr(bc), rows, out, act);
  if (pre != nullptr) *pre = z;
  return y;
}

// a·b for contiguous 2-D a [m, k] and b [k, n], either given transposed in memory.
torch::Tensor matmul(const torch::Tensor& a, bool trans_a, const torch::Tensor& b, bool trans_b) {
  if (!fast(a)) return torch::mm(trans_a ? a.t() : a, trans_b ? b.t() : b);
  const std::int64_t m = trans_a ? a.size(1) : a.size(0);
  const std::int64_t k = trans_a ? a.size(0) : a.size(1);
  const std::int64_t n = trans_b ? b.size(0) : b.size(1);
  torch::Tensor c = torch::empty({m, n}, a.options());
  onednn_sgemm(trans_a, trans_b, m, n, k, 1.0f, cptr(a), a.size(1), cptr(b), b.size(1), 0.0f,
               ptr(c), n);
  return c;
}

void check_batched(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  const bool shapes_ok = w.dim() == 3 && b.dim() == 3 && b.size(0) == w.size(0) && b.size(1) == 1 &&
                         b.size(2) == w.size(2) &&
                         ((x.dim() == 2 && x.size(1) == w.size(1)) ||
                          (x.dim() == 3 && x.size(0) == w.size(0) && x.size(2) == w.size(1)));
  if (!shapes_ok) {
    fail("batched_linear: expected x [B, in] or [E, B, in], W [E, in, out], b [E, 1, out]; got x " +
         c10::str(x.sizes()) + ", W " + c10::str(w.sizes()) + ", b " + c10::str(b.sizes()));
  }
}

// dL/dW of batched_linear, [E, in, out], from contiguous x and g.
torch::Tensor batched_weight_grad(const torch::Tensor& x, const torch::Tensor& g) {
  const bool shared = x.dim() == 2;
  const std::int64_t e = g.size(0), rows = g.size(1), out = g.size(2), in = x.size(-1);
  if (!fast(g)) {
    const torch::Tensor h = shared ? x.unsqueeze(0).expand({e, rows, in}) : x;
    return torch::bmm(h.transpose(1, 2), g);
  }
  torch::Tensor gw = torch::empty({e, in, out}, g.options());
  for (std::int64_t m = 0; m < e; ++m) {
    const float* xm = cptr(x) + (shared ? 0 : m * rows * in);
    onednn_sgemm(true, false, in, out, rows, 1.0f, xm, in, cptr(g) + m * rows * out, out, 0.0f,
                 ptr(gw) + m * in * out, out);
  }
  return gw;
}

// torch::nn::Linear's map with a backward that skips the gradients nobody asked for.
class LinearFunction : public torch::autograd::Function<LinearFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias,
                               Nonlinearity act) {
    const std::int64_t in = weight.size(1), out = weight.size(0);
    if (x.size(-1) != in || bias.dim() != 1 || bias.size(0) != out) {
      fail("linear: expected x [..., " + std::to_string(in) + "] and b [" + std::to_string(out) +
           "]; got x " + c10::str(x.sizes()) + ", b " + c10::str(bias.sizes()));
    }
    const torch::Tensor x2 = x.reshape({-1, in}).contiguous();
    const torch::Tensor w = weight.contiguous();
    torch::Tensor z;
    const torch::Tensor y = affine_rows(x2, w, bias, act, &z);
    // The activation's backward needs the output's sign (ReLU) or the pre-activation (SiLU).
    ctx->save_for_backward({x2, w, act == Nonlinearity::silu ? z : y});
    ctx->saved_data["act"] = static_cast<std::int64_t>(act);
    ctx->saved_data["shape"] = x.sizes().vec();
    std::vector<std::int64_t> shape = x.sizes().vec();
    shape.back() = out;
    return y.view(shape);
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor& x2 = saved[0];
    const torch::Tensor& w = saved[1];
    const auto act = static_cast<Nonlinearity>(ctx->saved_data["act"].toInt());
    const torch::Tensor g =
        activation_backward(grads[0].reshape({-1, w.size(0)}).contiguous(), saved[2], act);
    torch::Tensor gx, gw, gb;
    if (ctx->needs_input_grad(0)) {
      gx = matmul(g, false, w, false).view(ctx->saved_data["shape"].toIntVector());
    }
    if (ctx->needs_input_grad(1)) gw = matmul(g, true, x2, false);
    if (ctx->needs_input_grad(2)) gb = g.sum(0);
    return {gx, gw, gb, torch::Tensor()};
  }
};

// The ensemble's per-layer map over all members, with the same economy in its backward.
class BatchedLinearFunction : public torch::autograd::Function<BatchedLinearFunction> {
 public:
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, const torch::Tensor& x,
                               const torch::Tensor& weight, const torch::Tensor& bias,
                               Nonlinearity act) {
    const torch::Tensor xc = x.contiguous();
    const torch::Tensor w = weight.contiguous();
    torch::Tensor z;
    const torch::Tensor y = batched_linear_forward(xc, w, bias, act, &z);
    ctx->save_for_backward({xc, w, act == Nonlinearity::silu ? z : y});
    ctx->saved_data["act"] = static_cast<std::int64_t>(act);
    return y;
  }

  static torch::autograd::variable_list backward(torch::autograd::AutogradContext* ctx,
                                                 torch::autograd::variable_list grads) {
    const auto saved = ctx->get_saved_variables();
    const torch::Tensor& x = saved[0];
    const torch::Tensor& w = saved[1];
    const auto act = static_cast<Nonlinearity>(ctx->saved_data["act"].toInt());
    const torch::Tensor g = activation_backward(grads[0].contiguous(), saved[2], act);
    torch::Tensor gx, gw, gb;
    if (ctx->needs_input_grad(0)) gx = batched_linear_input_grad(g, w, x.dim() == 2);
    if (ctx->needs_input_grad(1)) gw = batched_weight_grad(x, g);
    if (ctx->needs_input_grad(2)) gb = g.sum(1, /*keepdim=*/true);
    return {gx, gw, gb, torch::Tensor()};
  }
};

}  // namespace

bool onednn_sgemm_available() {
  return onednn().ok();
}

bool sgemm_default_is_onednn() {
  const char* env = std::getenv("MAXINFO_SGEMM");
  const std::string choice = env == nullptr ? "" : env;
  if (choice.empty() || choice == "auto") return onednn().ok();
  if (choice == "torch") return false;
  if (choice == "onednn") {
    if (!onednn().ok()) {
      usage_fail(
          "MAXINFO_SGEMM=onednn, but dnnl_sgemm is not in this process (this libtorch does "
          "not load oneDNN's libdnnl.so.2); use MAXINFO_SGEMM=torch or leave it unset");
    }
    return true;
  }
  usage_fail("MAXINFO_SGEMM='" + choice +
             "': allowed are auto (oneDNN when present, the default), "
             "onednn and torch");
}

std::string sgemm_path(const c10::Device& device) {
  if (!device.is_cpu()) return "torch (" + device.str() + ")";
  return onednn_sgemm_enabled() ? "onednn" : "torch";
}

bool use_onednn_sgemm(bool on) {
  if (on && !onednn().ok()) {
    fail("use_onednn_sgemm: dnnl_sgemm is not in this process (libdnnl.so.2 not loaded)");
  }
  return enabled_flag().exchange(on);
}

bool onednn_sgemm_enabled() {
  return enabled_flag().load();
}

void sgemm(bool trans_a, bool trans_b, std::int64_t m, std::int64_t n, std::int64_t k, float alpha,
           const float* a, std::int64_t lda, const float* b, std::int64_t ldb, float beta, float* c,
           std::int64_t ldc) {
  if (m <= 0 || n <= 0) return;
  if (onednn_sgemm_enabled() && k > 0) {
    onednn_sgemm(trans_a, trans_b, m, n, k, alpha, a, lda, b, ldb, beta, c, ldc);
    return;
  }
  // torch on views of the same memory (from_blob never copies or frees).
  auto view = [](const float* p, std::int64_t rows, std::int64_t cols, std::int64_t ld) {
    return torch::from_blob(const_cast<float*>(p), {rows, cols}, {ld, 1}, torch::kFloat);
  };
  const torch::Tensor op_a = trans_a ? view(a, k, m, lda).t() : view(a, m, k, lda);
  const torch::Tensor op_b = trans_b ? view(b, n, k, ldb).t() : view(b, k, n, ldb);
  torch::Tensor out = view(c, m, n, ldc);
  const torch::Tensor product = torch::mm(op_a, op_b);
  if (beta == 0.0f) {
    out.copy_(product.mul(alpha));
  } else {
    out.mul_(beta).add_(product, alpha);
  }
}

torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                     Nonlinearity act) {
  return LinearFunction::apply(x, weight, bias, act);
}

torch::Tensor batched_linear(const torch::Tensor& x, const torch::Tensor& weight,
                             const torch::Tensor& bias, Nonlinearity act) {
  check_batched(x, weight, bias);
  return BatchedLinearFunction::apply(x, weight, bias, act);
}

torch::Tensor activation_backward(torch::Tensor g, const torch::Tensor& saved, Nonlinearity act) {
  if (act == Nonlinearity::none) return g;
  if (!fast(g)) {
    return act == Nonlinearity::relu ? at::threshold_backward(g, saved, 0)
                                     : at::silu_backward(g, saved);
  }
  const torch::Tensor gc = g.contiguous();
  const torch::Tensor sc = saved.contiguous();
  // A gradient nobody else holds is overwritten: writing a fresh multi-megabyte tensor costs a
  // cache miss per line, and the ensemble's layers make that most of this function's time.
  const bool own =
      gc.is_contiguous() && gc.use_count() <= 2 && !gc.is_view() && gc.storage().use_count() == 1;
  torch::Tensor out = own ? gc : torch::empty_like(gc);
  const std::int64_t n = gc.numel();
  if (act == Nonlinearity::relu) {
    relu_backward(cptr(gc), cptr(sc), ptr(out), n);
  } else {
    const Eigen::Map<const Eigen::ArrayXf> gm(cptr(gc), n), t(cptr(sc), n);
    Eigen::Map<Eigen::ArrayXf> o(ptr(out), n);
    // d silu(z)/dz = σ(z)(1 + z(1 − σ(z))), σ kept per block of 256 so that exp runs once per
    // element and o may be g's own memory.
    constexpr Eigen::Index kBlock = 256;
    Eigen::Array<float, kBlock, 1> sig;
    for (Eigen::Index i = 0; i < n; i += kBlock) {
      const Eigen::Index len = std::min<Eigen::Index>(kBlock, n - i);
      const auto ts = t.segment(i, len);
      sig.head(len) = (1.0f + (-ts).exp()).inverse();
      o.segment(i, len) = gm.segment(i, len) * sig.head(len) * (1.0f + ts * (1.0f - sig.head(len)));
    }
  }
  return out;
}

torch::Tensor batched_linear_forward(const torch::Tensor& x, const torch::Tensor& weight,
                                     const torch::Tensor& bias, Nonlinearity act,
                                     torch::Tensor* pre_activation) {
  check_batched(x, weight, bias);
  const bool shared = x.dim() == 2;
  const std::int64_t e = weight.size(0), in = weight.size(1), out = weight.size(2);
  const std::int64_t rows = x.size(-2);
  if (!fast(x)) {
    const torch::Tensor h = shared ? x.unsqueeze(0).expand({e, rows, in}) : x;
    const torch::Tensor z = torch::baddbmm(bias, h, weight);
    if (pre_activation != nullptr) *pre_activation = z;
    return torch_activation(z, act);
  }
  const torch::Tensor xc = x.contiguous();
  const torch::Tensor w = weight.contiguous();
  const torch::Tensor bc = bias.contiguous();
  torch::Tensor z = torch::empty({e, rows, out}, x.options());
  torch::Tensor y = act == Nonlinearity::silu ? torch::empty_like(z) : z;
  for (std::int64_t m = 0; m < e; ++m) {
    const float* xm = cptr(xc) + (shared ? 0 : m * rows * in);
    float* zm = ptr(z) + m * rows * out;
    onednn_sgemm(false, false, rows, out, in, 1.0f, xm, in, cptr(w) + m * in * out, out, 0.0f, zm,
                 out);
    bias_activation(zm, ptr(y) + m * rows * out, cptr(bc) + m * out, rows, out, act);
  }
  if (pre_activation != nullptr) *pre_activation = z;
  return y;
}

torch::Tensor batched_linear_input_grad(const torch::Tensor& g, const torch::Tensor& weight,
                                        bool sum_members) {
  const std::int64_t e = weight.size(0), in = weight.size(1), out = weight.size(2);
  if (g.dim() != 3 || g.size(0) != e || g.size(2) != out) {
    fail("batched_linear_input_grad: expected g [E, B, out] for W " + c10::str(weight.sizes()) +
         ", got " + c10::str(g.sizes()));
  }
  if (!fast(g)) {
    const torch::Tensor gx = torch::bmm(g, weight.transpose(1, 2));
    return sum_members ? gx.sum(0) : gx;
  }
  const std::int64_t rows = g.size(1);
  const torch::Tensor gc = g.contiguous();
  const torch::Tensor w = weight.contiguous();
  torch::Tensor gx = sum_members ? torch::empty({rows, in}, g.options())
                                 : torch::empty({e, rows, in}, g.options());
  for (std::int64_t m = 0; m < e; ++m) {
    // Summing over members accumulates into one [B, in] block (beta = 1 after the first).
    float* dst = ptr(gx) + (sum_members ? 0 : m * rows * in);
    const float beta = sum_members && m > 0 ? 1.0f : 0.0f;
    onednn_sgemm(false, true, rows, in, out, 1.0f, cptr(gc) + m * rows * out, out,
                 cptr(w) + m * in * out, out, beta, dst, in);
  }
  return gx;
}

}  // namespace maxinfo::deep
