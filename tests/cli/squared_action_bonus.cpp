// An exploration bonus that lives only in a test: registered at start-up of the binaries that
// link this file (test_deep_agents, and maxinfo-deep-test-agent: experiments/main.cpp plus this
// file), so the tests use it as a researcher adds one of their own: u(s, a) = c · |a|², with its
// own option agent.squared_action.scale.
#include <torch/torch.h>

#include <memory>

#include "maxinfo/core/option_schema.hpp"
#include "maxinfo/deep/agents/bonus.hpp"

namespace {

namespace md = maxinfo::deep;
namespace core = maxinfo::core;

struct SquaredActionOptions {
  double scale = 2.0;
};

class SquaredActionBonus final : public md::BonusModel {
 public:
  explicit SquaredActionBonus(double scale) : scale_(scale) {}
  torch::Tensor value(const torch::Tensor&, const torch::Tensor& action) override {
    return scale_ * action.square().sum(-1);
  }
  md::BonusStep gradient(const md::TransitionBatch&) override { return {{}, torch::zeros({})}; }
  torch::Tensor apply(const md::BonusStep& step) override { return step.loss; }
  void save(torch::serialize::OutputArchive&, const std::string&) const override {}
  void load(torch::serialize::InputArchive&, const std::string&) override {}

 private:
  double scale_;
};

const core::OptionSchema<SquaredActionOptions>& squared_action_options() {
  static const core::OptionSchema<SquaredActionOptions> schema = [] {
    core::OptionSchema<SquaredActionOptions> s;
    s.positive("squared_action.scale", &SquaredActionOptions::scale, "2.0", "the scale c");
    return s;
  }();
  return schema;
}

const bool registered =
    md::register_bonus({.info = {.name = "squared-action",
                                 .description = "c * |a|^2 (a test-only bonus)",
                                 .value_column = "squared_action"},
                        .options = squared_action_options().docs(),
                        .parse = [](const YAML::Node& agent) -> md::BonusMaker {
                          const double c = squared_action_options().parse(agent, "agent").scale;
                          return [c](std::int64_t, std::int64_t, c10::Device, std::uint64_t) {
                            return std::make_unique<SquaredActionBonus>(c);
                          };
                        }});

}  // namespace
