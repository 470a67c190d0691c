// A deep agent that lives only in a test: registered at start-up of the maxinfo-deep-test-agent
// binary (experiments/main.cpp plus this file), so CliDeep tests run it end to end through
// `maxinfo deep train`, as a researcher adds one of their own.
#include <torch/serialize/input-archive.h>
#include <torch/serialize/output-archive.h>

#include <memory>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/core/rng.hpp"
#include "maxinfo/deep/agents/archive.hpp"
#include "maxinfo/deep/agents/registry.hpp"

namespace {

namespace md = maxinfo::deep;
namespace core = maxinfo::core;

// Explores with actions uniform on [-scale, scale]^d, evaluates with a = 0, learns nothing.
class UniformRandom final : public md::Agent {
 public:
  UniformRandom(double scale, std::int64_t act_dim, std::uint64_t seed)
      : scale_(scale), act_dim_(act_dim), rng_(core::make_rng(seed, {7})) {}

  std::string name() const override { return "uniform-random"; }
  Eigen::VectorXd act(const Eigen::VectorXd&, std::int64_t, std::int64_t) override {
    Eigen::VectorXd a(act_dim_);
    for (Eigen::Index i = 0; i < a.size(); ++i) a[i] = scale_ * (2.0 * core::uniform01(rng_) - 1.0);
    return a;
  }
  Eigen::VectorXd evaluate(const Eigen::VectorXd&) override {
    return Eigen::VectorXd::Zero(act_dim_);
  }
  // The batch's largest |action| (at most scale, so a test can read the option back).
  std::vector<double> update(const md::TransitionBatch& batch, bool want_metrics) override {
    if (!want_metrics) return {};
    return {batch.action.abs().max().item<double>()};
  }
  std::vector<std::string> metric_names() const override { return {"max_abs_action"}; }
  void save(torch::serialize::OutputArchive& archive) const override {
    md::write_rng(archive, "uniform-random/rng", rng_);
  }
  void load(torch::serialize::InputArchive& archive) override {
    md::read_rng(archive, "uniform-random/rng", rng_);
  }

 private:
  double scale_;
  std::int64_t act_dim_;
  core::Rng rng_;
};

// Its options, declared once: the parse, the defaults and the docs row come from here.
struct UniformRandomOptions {
  double scale = 1.0;
};

const core::OptionSchema<UniformRandomOptions>& uniform_random_options() {
  static const core::OptionSchema<UniformRandomOptions> schema = [] {
    core::OptionSchema<UniformRandomOptions> s;
    s.number("scale", &UniformRandomOptions::scale, "1.0", "uniform-random: the action range",
             "0 < scale <= 1", [](double x) { return x > 0 && x <= 1; });
    return s;
  }();
  return schema;
}

const bool registered = md::register_agent(
    {.info = {.name = "uniform-random",
              .description = "uniform random actions on [-scale, scale] (a test-only agent)"},
     .options = uniform_random_options().docs(),
     .parse = [](const YAML::Node& agent) -> md::AgentMaker {
       const double scale = uniform_random_options().parse(agent, "agent").scale;
       return [scale](std::int64_t, std::int64_t act_dim, c10::Device, std::uint64_t seed, int) {
         return std::make_unique<UniformRandom>(scale, act_dim, seed);
       };
     }});

}  // namespace
