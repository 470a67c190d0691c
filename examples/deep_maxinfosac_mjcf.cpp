// MaxInfoSAC on your own MJCF file: pendulum-swingup with a heavier pole, trained for a few
// thousand steps into a run folder as `maxinfo deep train` would (docs/theory.md §5).
// Usage: deep_maxinfosac_mjcf MODEL.xml OUT_FOLDER [STEPS]
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <maxinfo/core/config.hpp>
#include <maxinfo/deep/train/trainer.hpp>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: %s MODEL.xml OUT_FOLDER [STEPS]\n", argv[0]);
    return 2;
  }
  const std::filesystem::path folder = argv[2];
  const std::string steps = argc > 3 ? argv[3] : "3000";
  maxinfo::core::Config config(maxinfo::deep::deep_defaults());  // the official code's defaults
  config.set("env.name=pendulum-swingup");
  config.set(std::string("env.model=") + argv[1]);  // replaces the task's MJCF
  config.set("agent.name=maxinfosac");
  config.set("steps=" + steps);
  config.set("batch_size=64");
  config.set("eval.every=" + steps);
  config.set("eval.episodes=2");
  std::filesystem::create_directories(folder);
  std::ofstream(folder / "config.yaml") << config.to_yaml_string();

  maxinfo::deep::TrainHooks hooks;
  hooks.quiet = true;
  // Parsed and checked once (a bad key throws here), then trained.
  const maxinfo::deep::RunSettings settings = maxinfo::deep::parse_run_settings(config);
  const auto summary = maxinfo::deep::train(settings, folder, /*resume=*/false, hooks);
  const auto& last = summary.evals.back();
  double mean = 0.0;
  for (double r : last.returns) mean += r / static_cast<double>(last.returns.size());
  std::printf("%lld steps at %.0f steps/s; evaluation return at step %lld: %.1f\n",
              static_cast<long long>(summary.steps_done), summary.steps_per_second,
              static_cast<long long>(last.step), mean);
  return summary.steps_done == std::stoll(steps) && std::isfinite(mean) ? 0 : 1;
}
