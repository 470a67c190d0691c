// The _maxinfo extension: maxinfo.gp, maxinfo.bandits and maxinfo.tabular (docs/python.md).
#include <pybind11/stl.h>

#include "convert.hpp"
#include "maxinfo/core/config.hpp"
#include "maxinfo/core/csv.hpp"

namespace maxinfo::python {
void bind_gp(py::module_& m);
void bind_bandits(py::module_& m);
void bind_tabular(py::module_& m);
}  // namespace maxinfo::python

PYBIND11_MODULE(_maxinfo, m) {
  namespace py = pybind11;
  namespace mp = maxinfo::python;
  mp::register_exceptions(m);
  m.doc() = "maxinfo's C++ core: Gaussian processes, bandit policies, finite MDPs";
  auto gp = m.def_submodule("gp");
  mp::bind_gp(gp);
  auto bandits = m.def_submodule("bandits");
  mp::bind_bandits(bandits);
  auto tabular = m.def_submodule("tabular");
  mp::bind_tabular(tabular);
  m.def(
      "load_yaml",
      [](const std::string& path) {
        return mp::from_yaml(maxinfo::core::load_yaml_file(path, "YAML file"));
      },
      py::arg("path"), "A YAML file (a run folder's config.yaml) as dicts and lists.");
  m.def(
      "read_csv",
      [](const std::string& path) {
        const maxinfo::core::CsvTable t = maxinfo::core::read_csv(path);
        return py::make_tuple(t.header, t.rows);
      },
      py::arg("path"),
      "(header, rows) of a CSV file, read as the CLI reads it: ValueError naming the file and "
      "line for a row with the wrong number of fields (a truncated row).");
}
