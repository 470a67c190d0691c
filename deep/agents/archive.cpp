#include "maxinfo/deep/agents/archive.hpp"

#include <torch/torch.h>

#include <sstream>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

void write_double(torch::serialize::OutputArchive& archive, const std::string& key, double value) {
  archive.write(key, torch::tensor(value, torch::kFloat64), /*is_buffer=*/true);
}

double read_double(torch::serialize::InputArchive& archive, const std::string& key) {
  torch::Tensor t;
  archive.read(key, t, /*is_buffer=*/true);
  return t.item<double>();
}

void write_int(torch::serialize::OutputArchive& archive, const std::string& key,
               std::int64_t value) {
  archive.write(key, torch::tensor(value, torch::kInt64), /*is_buffer=*/true);
}

std::int64_t read_int(torch::serialize::InputArchive& archive, const std::string& key) {
  torch::Tensor t;
  archive.read(key, t, /*is_buffer=*/true);
  return t.item<std::int64_t>();
}

void write_text(torch::serialize::OutputArchive& archive, const std::string& key,
                const std::string& text) {
  torch::Tensor bytes = torch::empty({static_cast<std::int64_t>(text.size())}, torch::kUInt8);
  std::copy(text.begin(), text.end(), bytes.data_ptr<std::uint8_t>());
  archive.write(key, bytes, /*is_buffer=*/true);
}

std::string read_text(torch::serialize::InputArchive& archive, const std::string& key) {
  torch::Tensor bytes;
  archive.read(key, bytes, /*is_buffer=*/true);
  bytes = bytes.contiguous();
  const auto* p = bytes.data_ptr<std::uint8_t>();
  return std::string(p, p + bytes.numel());
}

void write_rng(torch::serialize::OutputArchive& archive, const std::string& key,
               const core::Rng& rng) {
  std::ostringstream s;
  s << rng;
  write_text(archive, key, s.str());
}

void read_rng(torch::serialize::InputArchive& archive, const std::string& key, core::Rng& rng) {
  std::istringstream s(read_text(archive, key));
  s >> rng;
  if (!s) fail("checkpoint: the random engine state '" + key + "' does not parse");
}

void write_temperature(torch::serialize::OutputArchive& archive, const std::string& key,
                       const core::DualTemperature& t) {
  const core::DualTemperature::State s = t.state();
  archive.write(
      key,
      torch::tensor({s.log_value, s.m, s.v, static_cast<double>(s.steps), s.saturated ? 1.0 : 0.0},
                    torch::kFloat64),
      /*is_buffer=*/true);
}

void read_temperature(torch::serialize::InputArchive& archive, const std::string& key,
                      core::DualTemperature& t) {
  torch::Tensor v;
  archive.read(key, v, /*is_buffer=*/true);
  if (v.numel() != 5) fail("checkpoint: temperature '" + key + "' has the wrong size");
  v = v.contiguous();
  const double* p = v.data_ptr<double>();
  t.restore({p[0], p[1], p[2], static_cast<std::int64_t>(p[3]), p[4] != 0.0});
}

void write_generator(torch::serialize::OutputArchive& archive, const std::string& key,
                     const at::Generator& generator) {
  archive.write(key, generator.get_state(), /*is_buffer=*/true);
}

void read_generator(torch::serialize::InputArchive& archive, const std::string& key,
                    at::Generator& generator) {
  torch::Tensor state;
  archive.read(key, state, /*is_buffer=*/true);
  generator.set_state(state);
}

}  // namespace maxinfo::deep
