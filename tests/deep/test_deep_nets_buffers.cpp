// Replay buffer (ring, seeded sampling, checkpoints) and running normaliser (docs/theory.md §5.3).
#include <gtest/gtest.h>
#include <torch/torch.h>

#include <sstream>
#include <vector>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/nets/device.hpp"
#include "maxinfo/deep/nets/replay_buffer.hpp"
#include "maxinfo/deep/nets/running_normalizer.hpp"

namespace maxinfo::deep {
namespace {

// One thread and a fixed global seed: results must not depend on scheduling.
class DeepNetsBuffers : public ::testing::Test {
 protected:
  void SetUp() override {
    at::set_num_threads(1);
    torch::manual_seed(0);
  }
};

// Adds transition i: obs (i, -i), action (i/10), reward i, next_obs (i+1, -i-1), terminated
// when i == 3 (so a row's reward names the transition it holds).
void add_numbered(ReplayBuffer& buffer, int i) {
  const std::vector<double> obs{double(i), -double(i)};
  const std::vector<double> act{i / 10.0};
  const std::vector<double> next{i + 1.0, -i - 1.0};
  buffer.add(obs, act, i, next, i == 3);
}

TEST_F(DeepNetsBuffers, ReplayBufferWrapsAroundOverwritingTheOldest) {
  ReplayBuffer buffer(5, 2, 1);
  for (int i = 0; i < 7; ++i) add_numbered(buffer, i);
  EXPECT_EQ(buffer.size(), 5);
  EXPECT_EQ(buffer.next_row(), 2);
  EXPECT_EQ(buffer.total_added(), 7);
  const TransitionBatch all = buffer.gather(torch::arange(5));
  const std::vector<float> held{5, 6, 2, 3, 4};  // rows 0, 1 overwritten by transitions 5, 6
  for (int r = 0; r < 5; ++r) {
    const float i = held[r];
    EXPECT_EQ(all.reward[r].item<float>(), i);
    EXPECT_EQ(all.obs[r][0].item<float>(), i);
    EXPECT_EQ(all.obs[r][1].item<float>(), -i);
    EXPECT_FLOAT_EQ(all.action[r][0].item<float>(), i / 10.0f);
    EXPECT_EQ(all.next_obs[r][0].item<float>(), i + 1);
    EXPECT_EQ(all.terminated[r].item<float>(), i == 3 ? 1.0f : 0.0f);
  }
  EXPECT_EQ(all.obs.dtype(), torch::kFloat32);
}

TEST_F(DeepNetsBuffers, ReplayBufferSamplesDeterministicallyAndUniformlyUnderASeed) {
  ReplayBuffer buffer(8, 2, 1);
  for (int i = 0; i < 5; ++i) add_numbered(buffer, i);  // not full: only rows 0..4 are valid
  core::Rng a = core::make_rng(7, {core::stream_id(core::StreamPurpose::policy)});
  core::Rng b = core::make_rng(7, {core::stream_id(core::StreamPurpose::policy)});
  core::Rng c = core::make_rng(8, {core::stream_id(core::StreamPurpose::policy)});
  const TransitionBatch x = buffer.sample(256, a);
  const TransitionBatch y = buffer.sample(256, b);
  const TransitionBatch z = buffer.sample(256, c);
  EXPECT_TRUE(torch::equal(x.reward, y.reward));
  EXPECT_TRUE(torch::equal(x.obs, y.obs));
  EXPECT_FALSE(torch::equal(x.reward, z.reward));
  // Rows pair up: the sampled obs belongs to the sampled reward's transition.
  EXPECT_TRUE(torch::equal(x.obs.select(1, 0), x.reward));
  // Uniform over the 5 filled rows: 20000 draws, each share 0.2 within 5 binomial sds (0.014).
  const TransitionBatch big = buffer.sample(20000, a);
  for (int i = 0; i < 5; ++i) {
    const double share = (big.reward == float(i)).to(torch::kFloat64).mean().item<double>();
    EXPECT_NEAR(share, 0.2, 0.014) << "row " << i;
  }
  EXPECT_LE(big.reward.max().item<float>(), 4.0f);
}

TEST_F(DeepNetsBuffers, ReplayBufferRejectsBadTransitionsAndEmptySampling) {
  ReplayBuffer buffer(4, 2, 1);
  core::Rng rng = core::make_rng(1, {1});
  EXPECT_THROW(buffer.sample(1, rng), maxinfo::Error);
  const std::vector<double> obs{0, 0}, act{0}, bad_act{0, 0};
  EXPECT_THROW(buffer.add(obs, bad_act, 0, obs, false), maxinfo::Error);
  EXPECT_THROW(buffer.add(obs, act, std::nan(""), obs, false), maxinfo::Error);
  const std::vector<double> inf_obs{0, std::numeric_limits<double>::infinity()};
  EXPECT_THROW(buffer.add(obs, act, 0, inf_obs, false), maxinfo::Error);
  EXPECT_EQ(buffer.size(), 0);
  EXPECT_THROW(ReplayBuffer(0, 2, 1), maxinfo::UsageError);
}

TEST_F(DeepNetsBuffers, ReplayBufferRoundTripsThroughAnArchive) {
  ReplayBuffer buffer(5, 2, 1);
  for (int i = 0; i < 7; ++i) add_numbered(buffer, i);
  torch::serialize::OutputArchive out;
  buffer.save(out);
  std::stringstream bytes;
  out.save_to(bytes);
  ReplayBuffer restored(5, 2, 1);
  torch::serialize::InputArchive in;
  in.load_from(bytes);
  restored.load(in);
  EXPECT_EQ(restored.size(), 5);
  EXPECT_EQ(restored.next_row(), 2);
  EXPECT_EQ(restored.total_added(), 7);
  core::Rng a = core::make_rng(3, {1});
  core::Rng b = core::make_rng(3, {1});
  EXPECT_TRUE(torch::equal(buffer.sample(64, a).next_obs, restored.sample(64, b).next_obs));
  ReplayBuffer wrong(6, 2, 1);
  std::stringstream again;
  out.save_to(again);
  torch::serialize::InputArchive in2;
  in2.load_from(again);
  EXPECT_THROW(wrong.load(in2), maxinfo::Error);
}

TEST_F(DeepNetsBuffers, NormalizerMatchesTheClosedFormOverAllBatches) {
  // Three batches of different sizes and scales; the running statistics must equal the
  // population mean and std of their concatenation.
  const auto f64 = torch::TensorOptions().dtype(torch::kFloat64);
  const torch::Tensor scale = torch::tensor({1.0, 10.0, 0.01}, f64);
  const torch::Tensor shift = torch::tensor({-3.0, 100.0, 0.5}, f64);
  std::vector<torch::Tensor> batches;
  for (std::int64_t n : {7, 100, 33}) batches.push_back(torch::randn({n, 3}, f64) * scale + shift);
  RunningNormalizer norm(3);
  for (const auto& b : batches) norm->update(b.to(torch::kFloat32));
  const torch::Tensor all = torch::cat(batches).to(torch::kFloat32).to(torch::kFloat64);
  EXPECT_DOUBLE_EQ(norm->count(), 140.0);
  EXPECT_TRUE(torch::allclose(norm->mean(), all.mean(0), 1e-10, 1e-12));
  EXPECT_TRUE(torch::allclose(norm->stddev(), all.std(0, /*unbiased=*/false), 1e-10, 1e-12));
  // normalize gives zero mean / unit std on the data, and denormalize inverts it.
  const torch::Tensor z = norm->normalize(all);
  EXPECT_LT(z.mean(0).abs().max().item<double>(), 1e-9);
  EXPECT_LT((z.std(0, false) - 1.0).abs().max().item<double>(), 1e-9);
  EXPECT_LT((norm->denormalize(z) - all).abs().max().item<double>(), 1e-9);
}

TEST_F(DeepNetsBuffers, NormalizerFloorsTheStdCapsTheCountAndIsSavedWithItsModule) {
  RunningNormalizer norm(2, 1e-3, 50.0);
  const torch::Tensor constant_col = torch::stack({torch::full({40}, 2.5), torch::randn({40})}, 1);
  norm->update(constant_col);
  EXPECT_DOUBLE_EQ(norm->stddev()[0].item<double>(), 1e-3);
  norm->update(constant_col);
  EXPECT_DOUBLE_EQ(norm->count(), 50.0);
  std::stringstream bytes;
  torch::save(norm, bytes);
  RunningNormalizer restored(2, 1e-3, 50.0);
  torch::load(restored, bytes);
  EXPECT_TRUE(torch::equal(restored->mean(), norm->mean()));
  EXPECT_TRUE(torch::equal(restored->stddev(), norm->stddev()));
  EXPECT_DOUBLE_EQ(restored->count(), 50.0);
  EXPECT_THROW(norm->update(torch::zeros({3, 5})), maxinfo::Error);
}

TEST_F(DeepNetsBuffers, DeviceChoiceIsCpuByDefaultAndCudaOnlyWhenAvailable) {
  EXPECT_EQ(choose_device("cpu"), c10::Device(c10::kCPU));
  EXPECT_THROW(choose_device("gpu"), maxinfo::UsageError);
  if (!cuda_available()) {
    EXPECT_THROW(choose_device("cuda"), maxinfo::UsageError);
  }
}

}  // namespace
}  // namespace maxinfo::deep
