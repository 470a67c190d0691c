// What every extension of the Python module shares: Python values to YAML (configs and options),
// the C++ errors as Python exceptions, and long calls that release the GIL and stop on Ctrl-C.
#pragma once

#include <pybind11/pybind11.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <future>
#include <string>

#include <yaml-cpp/yaml.h>

#include "maxinfo/core/config.hpp"

namespace maxinfo::python {

namespace py = pybind11;

/// A Python value (None, bool, int, float, str, list/tuple, dict, numpy scalar or 1-d array) as
/// YAML; anything else raises ValueError naming `where`.
YAML::Node to_yaml(py::handle value, const std::string& where);

/// A YAML tree as Python (dicts, lists, and scalars as int, float, bool or str).
py::object from_yaml(const YAML::Node& node);

/// Merges `config` into cfg: a dict (keys as the config file's, nested) or a path to a YAML file.
void merge_config(core::Config& cfg, py::handle config);

/// UsageError → ValueError, Interrupted → KeyboardInterrupt, Error → RuntimeError.
void register_exceptions(py::module_& m);

/// Runs work() on its own thread with the GIL released; every 50 ms the calling thread takes the
/// GIL to check for signals (Ctrl-C). On a signal `stop` is set, which work() must poll (it then
/// throws or returns early), and the Python exception (KeyboardInterrupt) is raised once work()
/// has ended. work()'s own exception is rethrown.
template <class F>
auto run_interruptible(std::atomic<bool>& stop, F&& work) -> decltype(work()) {
  using Result = decltype(work());
  bool interrupted = false;
  std::future<Result> future;
  {
    py::gil_scoped_release release;
    future = std::async(std::launch::async, std::forward<F>(work));
    while (future.wait_for(std::chrono::milliseconds(50)) != std::future_status::ready) {
      if (interrupted) continue;
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) {
        interrupted = true;
        stop = true;
      }
    }
  }
  if (interrupted) {
    try {
      future.get();
    } catch (...) {
      // the work stopped because of the signal; KeyboardInterrupt is what the caller sees
    }
    throw py::error_already_set();
  }
  return future.get();
}

}  // namespace maxinfo::python
