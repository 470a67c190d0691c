#include "convert.hpp"

#include <pybind11/numpy.h>

#include <cmath>

#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"

namespace maxinfo::python {

YAML::Node to_yaml(py::handle value, const std::string& where) {
  if (value.is_none()) return YAML::Node(YAML::NodeType::Null);
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value))
    return YAML::Node(core::format_double(value.cast<double>()));
  if (py::isinstance<py::str>(value)) return YAML::Node(value.cast<std::string>());
  if (py::isinstance<py::dict>(value)) {
    YAML::Node map(YAML::NodeType::Map);
    for (auto item : value.cast<py::dict>()) {
      const std::string key = py::str(item.first).cast<std::string>();
      map[key] = to_yaml(item.second, where.empty() ? key : where + "." + key);
    }
    return map;
  }
  if (py::isinstance<py::array>(value)) {
    const py::array a = value.cast<py::array>();
    if (a.ndim() == 0) return to_yaml(a.attr("item")(), where);
    if (a.ndim() != 1) throw UsageError(where + ": only 1-d arrays can be config values");
    return to_yaml(a.attr("tolist")(), where);
  }
  if (py::isinstance<py::list>(value) || py::isinstance<py::tuple>(value)) {
    YAML::Node seq(YAML::NodeType::Sequence);
    std::size_t i = 0;
    for (auto item : value) seq.push_back(to_yaml(item, where + "[" + std::to_string(i++) + "]"));
    return seq;
  }
  // numpy scalars (np.float64, np.int64, ...) have item()
  if (py::hasattr(value, "item") && py::hasattr(value, "dtype"))
    return to_yaml(value.attr("item")(), where);
  throw UsageError(where + ": a " + py::str(value.get_type().attr("__name__")).cast<std::string>() +
                   " cannot be a config value (use None, bool, int, float, str, list or dict)");
}

py::object from_yaml(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Map: {
      py::dict d;
      for (auto kv : node) d[py::str(kv.first.Scalar())] = from_yaml(kv.second);
      return d;
    }
    case YAML::NodeType::Sequence: {
      py::list l;
      for (const YAML::Node& n : node) l.append(from_yaml(n));
      return l;
    }
    case YAML::NodeType::Scalar: {
      const std::string& s = node.Scalar();
      if (node.Tag() != "!" && node.Tag() != "tag:yaml.org,2002:str") {
        if (s == "true") return py::bool_(true);
        if (s == "false") return py::bool_(false);
        try {
          std::size_t used = 0;
          const long long i = std::stoll(s, &used);
          if (used == s.size()) return py::int_(i);
        } catch (const std::exception&) {
        }
        if (const auto d = core::parse_double(s)) return py::float_(*d);
      }
      return py::str(s);
    }
    default:
      return py::none();
  }
}

void merge_config(core::Config& cfg, py::handle config) {
  if (config.is_none()) return;
  if (py::isinstance<py::str>(config) || py::hasattr(config, "__fspath__")) {
    cfg.merge_file(py::str(config).cast<std::string>());
    return;
  }
  if (!py::isinstance<py::dict>(config))
    throw UsageError("config: expected a dict or the path of a YAML file");
  cfg.merge_node(to_yaml(config, ""), "the config dict");
}

void register_exceptions(py::module_& m) {
  (void)m;
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const UsageError& e) {
      PyErr_SetString(PyExc_ValueError, e.what());
    } catch (const Error& e) {
      PyErr_SetString(PyExc_RuntimeError, e.what());
    }
  });
}

}  // namespace maxinfo::python
