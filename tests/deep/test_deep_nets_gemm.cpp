// The deep module's matrix products (deep/nets/gemm.hpp): oneDNN's sgemm and the autograd layers
// built on it, against torch's own float64 products and autograd.
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <cstdlib>
#include <limits>
#include <string>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/deep/nets/gemm.hpp"

namespace maxinfo::deep {
namespace {

class DeepNetsGemm : public ::testing::Test {
 protected:
  void SetUp() override {
    at::set_num_threads(1);
    torch::manual_seed(3);
  }
  void TearDown() override {
    use_onednn_sgemm(sgemm_default_is_onednn());  // back to what MAXINFO_SGEMM chose
  }
};

// The backends to check: torch's always, oneDNN's where the process has it.
std::vector<bool> backends() {
  std::vector<bool> b{false};
  if (onednn_sgemm_available()) b.push_back(true);
  return b;
}

double max_abs(const torch::Tensor& t) {
  return t.abs().max().item<double>();
}

// torch's float64 reference of each fused activation.
torch::Tensor reference_activation(const torch::Tensor& z, Nonlinearity act) {
  if (act == Nonlinearity::relu) return torch::relu(z);
  if (act == Nonlinearity::silu) return torch::silu(z);
  return z;
}

const Nonlinearity kActivations[] = {Nonlinearity::none, Nonlinearity::relu, Nonlinearity::silu};

TEST_F(DeepNetsGemm, OneDnnIsFoundAndOnByDefaultWithDebiansLibtorch) {
  // Debian's libtorch links libdnnl.so.2; without it every product costs about 2x. Where it is
  // missing, the torch path is what every other test of this label exercises.
  if (!onednn_sgemm_available())
    GTEST_SKIP() << "dnnl_sgemm is not in this process: torch path only";
  const char* env = std::getenv("MAXINFO_SGEMM");
  const bool torch_chosen = env != nullptr && std::string(env) == "torch";
  EXPECT_EQ(onednn_sgemm_enabled(), !torch_chosen);
  EXPECT_EQ(sgemm_path(c10::Device(c10::kCPU)), torch_chosen ? "torch" : "onednn");
}

TEST_F(DeepNetsGemm, TheProductPathFollowsTheSwitchAndNamesTheDevice) {
  use_onednn_sgemm(false);
  EXPECT_EQ(sgemm_path(c10::Device(c10::kCPU)), "torch");
  EXPECT_EQ(sgemm_path(c10::Device(c10::kCUDA, 0)), "torch (cuda:0)");
  if (onednn_sgemm_available()) {
    use_onednn_sgemm(true);
    EXPECT_EQ(sgemm_path(c10::Device(c10::kCPU)), "onednn");
  } else {
    EXPECT_THROW(use_onednn_sgemm(true), Error);
  }
}

TEST_F(DeepNetsGemm, SgemmMatchesAFloat64ProductForEveryTransposeCaseAndStride) {
  const std::int64_t m = 13, n = 7, k = 29, pad = 3;  // leading dimensions padded by 3
  for (bool onednn : backends()) {
    use_onednn_sgemm(onednn);
    for (bool ta : {false, true}) {
      for (bool tb : {false, true}) {
        // A is [m, k] (or [k, m] stored when transposed), rows padded: lda = cols + pad.
        const torch::Tensor a_store = torch::randn({ta ? k : m, (ta ? m : k) + pad});
        const torch::Tensor b_store = torch::randn({tb ? n : k, (tb ? k : n) + pad});
        torch::Tensor c_store = torch::randn({m, n + pad});
        const torch::Tensor a = a_store.narrow(1, 0, ta ? m : k);
        const torch::Tensor b = b_store.narrow(1, 0, tb ? k : n);
        const torch::Tensor op_a = (ta ? a.t() : a).to(torch::kFloat64);
        const torch::Tensor op_b = (tb ? b.t() : b).to(torch::kFloat64);
        const torch::Tensor c0 = c_store.narrow(1, 0, n).to(torch::kFloat64);
        const float alpha = 0.75f, beta = -0.5f;
        const torch::Tensor expected = alpha * torch::mm(op_a, op_b) + beta * c0;
        const torch::Tensor pad_before = c_store.narrow(1, n, pad).clone();
        sgemm(ta, tb, m, n, k, alpha, a_store.data_ptr<float>(), a_store.size(1),
              b_store.data_ptr<float>(), b_store.size(1), beta, c_store.data_ptr<float>(),
              c_store.size(1));
        const torch::Tensor got = c_store.narrow(1, 0, n).to(torch::kFloat64);
        EXPECT_LE(max_abs(got - expected), 1e-4)
            << "onednn " << onednn << " ta " << ta << " tb " << tb;
        // The padding between rows is never written.
        EXPECT_TRUE(torch::equal(c_store.narrow(1, n, pad), pad_before));
      }
    }
    // beta = 0 ignores C entirely, NaNs included.
    torch::Tensor c = torch::full({m, n}, std::numeric_limits<float>::quiet_NaN());
    const torch::Tensor a = torch::randn({m, k}), b = torch::randn({k, n});
    sgemm(false, false, m, n, k, 1.0f, a.data_ptr<float>(), k, b.data_ptr<float>(), n, 0.0f,
          c.data_ptr<float>(), n);
    EXPECT_LE(max_abs(c.to(torch::kFloat64) - torch::mm(a, b).to(torch::kFloat64)), 1e-4);
  }
}

TEST_F(DeepNetsGemm, LinearMatchesTorchLinearInValueAndEveryGradient) {
  for (bool onednn : backends()) {
    use_onednn_sgemm(onednn);
    for (const Nonlinearity act : kActivations) {
      for (const std::vector<std::int64_t>& shape :
           {std::vector<std::int64_t>{11, 9}, std::vector<std::int64_t>{2, 5, 9}}) {
        const torch::Tensor x0 = torch::randn(shape);
        const torch::Tensor w0 = torch::randn({4, 9});
        const torch::Tensor b0 = torch::randn({4});
        auto leaf = [](const torch::Tensor& t, bool f64) {
          return (f64 ? t.to(torch::kFloat64) : t.clone()).requires_grad_(true);
        };
        const torch::Tensor x = leaf(x0, false), w = leaf(w0, false), b = leaf(b0, false);
        const torch::Tensor xr = leaf(x0, true), wr = leaf(w0, true), br = leaf(b0, true);
        const torch::Tensor y = linear(x, w, b, act);
        const torch::Tensor yr =
            reference_activation(torch::nn::functional::linear(xr, wr, br), act);
        ASSERT_EQ(y.sizes(), yr.sizes());
        EXPECT_LE(max_abs(y.to(torch::kFloat64) - yr), 1e-5);
        // Both signs occur, so the ReLU mask is exercised.
        if (act == Nonlinearity::relu) {
          EXPECT_GT((yr == 0).sum().item<int>(), 0);
          EXPECT_GT((yr > 0).sum().item<int>(), 0);
        }
        // A non-uniform upstream gradient, so transposed or swapped factors cannot pass.
        const torch::Tensor up = torch::randn(yr.sizes());
        (y * up).sum().backward();
        (yr * up.to(torch::kFloat64)).sum().backward();
        EXPECT_LE(max_abs(x.grad().to(torch::kFloat64) - xr.grad()), 1e-5);
        EXPECT_LE(max_abs(w.grad().to(torch::kFloat64) - wr.grad()), 1e-4);
        EXPECT_LE(max_abs(b.grad().to(torch::kFloat64) - br.grad()), 1e-4);
      }
    }
  }
}

TEST_F(DeepNetsGemm, LinearSkipsTheGradientsNobodyAsksFor) {
  const torch::Tensor x = torch::randn({6, 5}).requires_grad_(true);
  const torch::Tensor w = torch::randn({3, 5}).requires_grad_(true);
  const torch::Tensor b = torch::randn({3}).requires_grad_(true);
  const torch::Tensor gx = torch::autograd::grad({linear(x, w, b).square().sum()}, {x})[0];
  EXPECT_TRUE(gx.defined());
  EXPECT_FALSE(w.grad().defined());
  EXPECT_FALSE(b.grad().defined());
}

TEST_F(DeepNetsGemm, BatchedLinearMatchesBaddbmmForSharedAndPerMemberInputs) {
  const std::int64_t e = 3, rows = 10, in = 6, out = 4;
  for (bool onednn : backends()) {
    use_onednn_sgemm(onednn);
    for (const auto& [shared, act] :
         {std::pair{true, Nonlinearity::none}, std::pair{false, Nonlinearity::none},
          std::pair{true, Nonlinearity::silu}, std::pair{false, Nonlinearity::relu}}) {
      const torch::Tensor x0 = shared ? torch::randn({rows, in}) : torch::randn({e, rows, in});
      const torch::Tensor w0 = torch::randn({e, in, out});
      const torch::Tensor b0 = torch::randn({e, 1, out});
      const torch::Tensor x = x0.clone().requires_grad_(true);
      const torch::Tensor w = w0.clone().requires_grad_(true);
      const torch::Tensor b = b0.clone().requires_grad_(true);
      const torch::Tensor xr = x0.to(torch::kFloat64).requires_grad_(true);
      const torch::Tensor wr = w0.to(torch::kFloat64).requires_grad_(true);
      const torch::Tensor br = b0.to(torch::kFloat64).requires_grad_(true);
      const torch::Tensor y = batched_linear(x, w, b, act);
      const torch::Tensor zr =
          torch::baddbmm(br, shared ? xr.unsqueeze(0).expand({e, rows, in}) : xr, wr);
      const torch::Tensor yr = reference_activation(zr, act);
      EXPECT_LE(max_abs(y.to(torch::kFloat64) - yr), 1e-5);
      torch::Tensor z;
      EXPECT_LE(max_abs(batched_linear_forward(x0, w0, b0, act, &z) - y.detach()), 0.0);
      // ReLU's pre-activation may be its output (the fast path works in place): same signs.
      if (act != Nonlinearity::relu) {
        EXPECT_LE(max_abs(z.to(torch::kFloat64) - zr), 1e-5);
      }
      const torch::Tensor up = torch::randn({e, rows, out});
      (y * up).sum().backward();
      (yr * up.to(torch::kFloat64)).sum().backward({}, /*retain_graph=*/true);
      EXPECT_LE(max_abs(x.grad().to(torch::kFloat64) - xr.grad()), 1e-5) << "shared " << shared;
      // activation_backward on z, then the input-gradient helper, give the same input gradient.
      const torch::Tensor gz = activation_backward(up, z, act);
      const torch::Tensor gzr =
          torch::autograd::grad({(yr * up.to(torch::kFloat64)).sum()}, {zr},
                                /*grad_outputs=*/{}, /*retain_graph=*/true)[0];
      EXPECT_LE(max_abs(gz.to(torch::kFloat64) - gzr), 1e-5);
      EXPECT_LE(max_abs(w.grad().to(torch::kFloat64) - wr.grad()), 1e-4);
      EXPECT_LE(max_abs(b.grad().to(torch::kFloat64) - br.grad()), 1e-4);
      // The hand-written-backward helper gives the same input gradient.
      const torch::Tensor g = batched_linear_input_grad(gz, w0, shared);
      EXPECT_LE(max_abs(g.to(torch::kFloat64) - xr.grad()), 1e-5);
    }
  }
}

TEST_F(DeepNetsGemm, ReluBackwardEqualsTorchsThresholdBackwardBitForBit) {
  // Every length from 0 to 37 covers the vector lanes and the scalar tail; the saved outputs
  // hold +0, -0 and denormals besides both signs, the upstream gradient NaN and ±inf. (Without
  // oneDNN the torch path runs, which is threshold_backward itself.)
  if (onednn_sgemm_available()) use_onednn_sgemm(true);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const float tiny = std::numeric_limits<float>::denorm_min();
  for (std::int64_t n = 0; n <= 37; ++n) {
    torch::Tensor t = torch::randn({n});
    torch::Tensor g = torch::randn({n});
    const float specials_t[] = {0.0f, -0.0f, tiny, -tiny};
    const float specials_g[] = {nan, inf, -inf, -0.0f};
    for (std::int64_t i = 0; i < n; i += 3) t[i] = specials_t[(i / 3) % 4];
    for (std::int64_t i = 1; i < n; i += 4) g[i] = specials_g[(i / 4) % 4];
    const torch::Tensor expected = at::threshold_backward(g, t, 0);
    // Into a new tensor (g still held here), and in g's own memory (its only handle moved in).
    const torch::Tensor copy = activation_backward(g, t, Nonlinearity::relu);
    const torch::Tensor moved = activation_backward(g.clone(), t, Nonlinearity::relu);
    for (const torch::Tensor& got : {copy, moved}) {
      ASSERT_EQ(got.sizes(), expected.sizes());
      EXPECT_TRUE(torch::equal(got.view(torch::kInt32), expected.view(torch::kInt32))) << "n " << n;
    }
  }
}

TEST_F(DeepNetsGemm, ProductsAreBitIdenticalAtOneAndTwoThreads) {
  // oneDNN is pinned to one OpenMP thread per call, so the thread count cannot change the order
  // of its sums (reproducibility: results identical for any thread count).
  const torch::Tensor x = torch::randn({256, 256});
  const torch::Tensor w = torch::randn({256, 256});
  const torch::Tensor b = torch::randn({256});
  at::set_num_threads(1);
  const torch::Tensor one = linear(x, w, b);
  at::set_num_threads(2);
  const torch::Tensor two = linear(x, w, b);
  at::set_num_threads(1);
  EXPECT_TRUE(torch::equal(one, two));
}

TEST_F(DeepNetsGemm, BadShapesAreRefusedWithTheShapes) {
  const torch::Tensor x = torch::randn({4, 5});
  EXPECT_THROW(linear(x, torch::randn({3, 6}), torch::randn({3})), std::exception);
  try {
    batched_linear(x, torch::randn({2, 6, 3}), torch::randn({2, 1, 3}));
    FAIL() << "expected an error";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find("[4, 5]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace maxinfo::deep
