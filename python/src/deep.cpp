// maxinfo.deep (the _deep extension, loaded only when maxinfo.deep is used: it links libtorch):
// train one seed of `maxinfo deep train` into a run folder (docs/python.md).
#include <pybind11/stl.h>

#include <atomic>

#include "convert.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/options.hpp"
#include "maxinfo/core/run_folder.hpp"
#include "maxinfo/deep/agents/registry.hpp"
#include "maxinfo/deep/envs/registry.hpp"
#include "maxinfo/deep/nets/device.hpp"
#include "maxinfo/deep/nets/gemm.hpp"
#include "maxinfo/deep/train/trainer.hpp"

namespace maxinfo::python {
namespace {

std::string train(py::handle config, const std::string& out, bool force, int threads) {
  core::Config cfg(deep::deep_defaults());
  merge_config(cfg, config);
  const core::OptionsReader keys(cfg.root(), "");  // the top-level keys, as the CLI reads them
  if (const std::string e = keys.text("experiment"); e != "deep")
    throw UsageError("config key 'experiment' = '" + e + "': this config is for `maxinfo " + e +
                     "`, not maxinfo.deep.train");
  if (keys.integer("replicates", 1) != 1)
    throw UsageError(
        "config key 'replicates': maxinfo.deep.train runs one seed (set seed and "
        "call it per seed), `maxinfo deep train` runs several");
  if (threads < 1) throw UsageError("threads: expected an integer >= 1");
  const deep::RunSettings settings = deep::parse_run_settings(cfg);  // before a folder exists
  core::RunFolder folder = core::RunFolder::create(out, force);
  folder.set_command_line({"python", "maxinfo.deep.train"});
  folder.write_text("config.yaml", cfg.to_yaml_string());
  // As the CLI's run folders: marked incomplete until training has ended (a Ctrl-C leaves it so).
  folder.write_meta({{"command", "python deep.train"}, {"complete", false}});
  deep::configure_cpu_runtime(1);  // one libtorch and OpenBLAS thread per product, as the CLI
  std::atomic<bool> stop{false};
  deep::TrainHooks hooks;
  hooks.quiet = true;
  hooks.threads = threads;
  hooks.keep_going = [&stop](std::int64_t) { return !stop.load(); };
  const deep::TrainSummary s =
      run_interruptible(stop, [&] { return deep::train(settings, folder.path(), false, hooks); });
  folder.write_meta({{"command", "python deep.train"},
                     {"complete", true},
                     {"training_complete", true},
                     {"steps", s.steps_done},
                     {"seeds", {{"master", settings.seed}}},
                     {"sgemm", deep::sgemm_path(deep::choose_device(settings.device))},
                     {"steps_per_second_last_session", s.steps_per_second},
                     {"compute_threads", threads}});
  folder.commit();
  return folder.target().string();
}

}  // namespace

}  // namespace maxinfo::python

PYBIND11_MODULE(_deep, m) {
  namespace py = pybind11;
  maxinfo::python::register_exceptions(m);
  m.doc() = "SAC, MaxInfoSAC and ε-MaxInfoSAC on MuJoCo tasks (libtorch)";
  m.def("train", &maxinfo::python::train, py::arg("config"), py::arg("out"), py::kw_only(),
        py::arg("force") = false, py::arg("threads") = 1,
        "Trains one seed of a `maxinfo deep train` config (a dict or YAML path) into the run "
        "folder `out` (refused if it holds files, unless force) and returns its path: "
        "config.yaml, train.csv, eval.csv, episodes.csv, checkpoint.pt, meta.json (no plots). "
        "The GIL is released; Ctrl-C stops at the next step (the folder keeps what was logged).");
  m.def(
      "default_config", [] { return maxinfo::python::from_yaml(maxinfo::deep::deep_defaults()); },
      "Every key of a deep run's config with its default, as a dict.");
  m.def(
      "list_environments",
      [] {
        py::list l;
        for (const std::string& n : maxinfo::deep::environment_names()) l.append(n);
        return l;
      },
      "The registered task names.");
}
