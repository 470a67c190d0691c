#pragma once

// The deep module's matrix products. On the CPU in float32 they go to oneDNN's dnnl_sgemm, found
// at run time in libdnnl.so.2 (which Debian's libtorch already loads): it has AVX-512 kernels
// where the CPU does, about twice the rate of the OpenBLAS Haswell kernels torch::mm reaches here
// (docs/performance.md, Deep). Each call runs on one OpenMP thread. Elsewhere (another device or
// dtype, oneDNN absent, or switched off) the same functions use torch's own products. The layers
// are autograd functions whose backward computes only the gradients that are needed.
// Contract: results never depend on the thread count (Trainer.ResultsDoNotDependOnTheThreadCount).

#include <torch/torch.h>

#include <cstdint>
#include <string>

namespace maxinfo::deep {

// True when dnnl_sgemm is present in this process.
bool onednn_sgemm_available();

// The setting the process starts with, from the environment variable MAXINFO_SGEMM: auto or unset
// (oneDNN when present), onednn (UsageError when absent) or torch; another value is a UsageError.
bool sgemm_default_is_onednn();

// The product path float32 work on `device` takes now: "onednn", "torch", or "torch (cuda:0)"
// off the CPU (recorded in a deep run's meta.json as sgemm).
std::string sgemm_path(const c10::Device& device);

// Switches the CPU float32 products between oneDNN (true, the default when present) and torch's
// own (false, for benchmarks and tests); returns the previous setting. Process-wide.
bool use_onednn_sgemm(bool on);

// True when CPU float32 products currently go to oneDNN.
bool onednn_sgemm_enabled();

// Row-major C[m, n] = alpha·op(A)·op(B) + beta·C on one thread; op transposes when trans_* is
// true. Uses oneDNN when enabled, else torch::mm on views of the same memory.
void sgemm(bool trans_a, bool trans_b, std::int64_t m, std::int64_t n, std::int64_t k, float alpha,
           const float* a, std::int64_t lda, const float* b, std::int64_t ldb, float beta, float* c,
           std::int64_t ldc);

// The activation a layer applies in the same pass as its bias (and within its autograd node).
enum class Nonlinearity { none, relu, silu };

// y = act(x·Wᵀ + b) for x [..., in], W [out, in] and b [out] (torch::nn::Linear's layout);
// differentiable in all three.
torch::Tensor linear(const torch::Tensor& x, const torch::Tensor& weight, const torch::Tensor& bias,
                     Nonlinearity act = Nonlinearity::none);

// y[e] = act(x[e]·W[e] + b[e]) for x [E, B, in], or x [B, in] shared by all members,
// W [E, in, out] and b [E, 1, out]: one call per layer of the batched ensemble; differentiable in
// all three.
torch::Tensor batched_linear(const torch::Tensor& x, const torch::Tensor& weight,
                             const torch::Tensor& bias, Nonlinearity act = Nonlinearity::none);

// batched_linear's value without autograd, [E, B, out] (for hand-written backward passes);
// *pre_activation, when given, receives what activation_backward needs: x·W + b (for ReLU, on
// the CPU fast path, the output itself, which has the same signs).
torch::Tensor batched_linear_forward(const torch::Tensor& x, const torch::Tensor& weight,
                                     const torch::Tensor& bias,
                                     Nonlinearity act = Nonlinearity::none,
                                     torch::Tensor* pre_activation = nullptr);

// dL/dz from g = dL/dy for y = act(z), given z (or, for ReLU, y itself); no autograd. Works in
// g's memory when the caller passes its only handle (std::move), else in a new tensor.
torch::Tensor activation_backward(torch::Tensor g, const torch::Tensor& saved, Nonlinearity act);

// The input gradient of batched_linear given g = dL/dy [E, B, out]: g[e]·W[e]ᵀ, [E, B, in], or
// summed over the members, [B, in], when sum_members (the shared-input case); no autograd.
torch::Tensor batched_linear_input_grad(const torch::Tensor& g, const torch::Tensor& weight,
                                        bool sum_members);

}  // namespace maxinfo::deep
