// maxinfo.gp: GaussianProcess, the kernels by name, information gain (docs/python.md).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>
#include <optional>
#include <string>

#include "convert.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/core/numeric_text.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/information_gain.hpp"
#include "maxinfo/gp/likelihood.hpp"

namespace maxinfo::python {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A Python number or numpy scalar (np.float32, np.int64, a 0-d array) as a double; nullopt for
// anything else (a sequence, an array with dimensions, a string).
std::optional<double> scalar(py::handle v) {
  if (py::isinstance<py::bool_>(v) || py::isinstance<py::str>(v)) return std::nullopt;
  if (py::isinstance<py::float_>(v) || py::isinstance<py::int_>(v)) return v.cast<double>();
  if (py::isinstance<py::array>(v)) {
    const py::array a = v.cast<py::array>();
    if (a.ndim() != 0) return std::nullopt;
    return scalar(a.attr("item")());
  }
  // numpy scalars (np.float32, np.int64, ...) have item() and a dtype
  if (py::hasattr(v, "item") && py::hasattr(v, "dtype")) return scalar(v.attr("item")());
  return std::nullopt;
}

std::string type_name(py::handle v) {
  return py::str(v.get_type().attr("__name__")).cast<std::string>();
}

// A 1-d sequence of numbers (list, tuple, array of any numeric dtype) as a vector; UsageError
// naming `name` and `what` otherwise.
Eigen::VectorXd numbers(py::handle v, const std::string& name, const std::string& what) {
  if (py::isinstance<py::str>(v) || py::isinstance<py::bytes>(v) || v.is_none())
    throw UsageError(name + ": expected " + what + ", got a " + type_name(v));
  const py::array a = py::array::ensure(v);  // null (the error cleared) when not array-like
  if (!a || a.ndim() != 1)
    throw UsageError(name + ": expected " + what + ", got a " + type_name(v) +
                     (a ? " of " + std::to_string(a.ndim()) + " dimensions" : std::string()));
  const auto kind = a.dtype().kind();
  if (kind != 'f' && kind != 'i' && kind != 'u')
    throw UsageError(name + ": expected " + what + ", got a " + type_name(v) + " of dtype " +
                     py::str(a.dtype()).cast<std::string>());
  return a.cast<Array>().cast<Eigen::VectorXd>();
}

// A kernel from its name and parameters: lengthscale a number (isotropic) or one per dimension.
gp::Kernel make_kernel(const std::string& name, int dim, py::handle lengthscale,
                       double outputscale) {
  const gp::KernelType type = gp::parse_kernel_type(name);
  if (const auto ell = scalar(lengthscale)) {
    if (dim < 1) throw UsageError("dim: expected an integer >= 1, got " + std::to_string(dim));
    return gp::Kernel::isotropic(type, dim, *ell, outputscale);
  }
  const Eigen::VectorXd ls =
      numbers(lengthscale, "lengthscale", "a number or one number per dimension");
  if (dim > 0 && ls.size() != dim)
    throw UsageError("lengthscale: " + std::to_string(ls.size()) +
                     " values for dim = " + std::to_string(dim));
  return gp::Kernel(type, ls, outputscale);
}

// Points as an n × d matrix: a (n, d) array, or a (d,) array for one point when d = dim.
Eigen::MatrixXd points(const Array& x, int dim, const char* name) {
  Eigen::MatrixXd m;
  if (x.ndim() == 1 && dim == 1) {
    m = Eigen::Map<const Eigen::VectorXd>(x.data(), x.shape(0));
  } else if (x.ndim() == 1) {
    if (x.shape(0) != dim)
      throw UsageError(std::string(name) + ": expected " + std::to_string(dim) +
                       " coordinates, got shape (" + std::to_string(x.shape(0)) + ",)");
    m = Eigen::Map<const Eigen::RowVectorXd>(x.data(), dim);
  } else {
    if (x.ndim() != 2 || x.shape(1) != dim)
      throw UsageError(std::string(name) + ": expected shape (n, " + std::to_string(dim) + ")");
    m = Eigen::Map<const RowMatrix>(x.data(), x.shape(0), x.shape(1));
  }
  if (!m.allFinite()) throw UsageError(std::string(name) + ": every value must be finite");
  return m;
}

py::dict kernel_dict(const gp::Kernel& k) {
  py::dict d;
  d["name"] = gp::kernel_type_name(k.type());
  d["lengthscale"] = Eigen::VectorXd(k.lengthscales());
  d["outputscale"] = k.outputscale();
  return d;
}

}  // namespace

void bind_gp(py::module_& m) {
  m.doc() = "Gaussian-process regression with incremental updates, kernels, information gain";
  m.def("kernel_names", &gp::kernel_type_names, "Every kernel name, in a stable order.");
  m.def(
      "kernel_matrix",
      [](const std::string& name, const Array& A, py::object B, py::handle lengthscale,
         double outputscale) {
        const int dim = A.ndim() == 2 ? static_cast<int>(A.shape(1)) : 1;
        const gp::Kernel k = make_kernel(name, dim, lengthscale, outputscale);
        const Eigen::MatrixXd a = points(A, dim, "A");
        if (B.is_none()) return k.matrix(a);
        return k.matrix(a, points(B.cast<Array>(), dim, "B"));
      },
      py::arg("name"), py::arg("A"), py::arg("B") = py::none(), py::arg("lengthscale") = 0.2,
      py::arg("outputscale") = 1.0,
      "K(A, B) (|A| × |B|) of kernel `name` on the rows of A and B (B = A when omitted).");
  m.def(
      "information_gain",
      [](const Array& X, const std::string& kernel, py::handle lengthscale, double outputscale,
         double noise_variance) {
        const int dim = X.ndim() == 2 ? static_cast<int>(X.shape(1)) : 1;
        return gp::set_information_gain(make_kernel(kernel, dim, lengthscale, outputscale),
                                        noise_variance, points(X, dim, "X"));
      },
      py::arg("X"), py::arg("kernel") = "rbf", py::arg("lengthscale") = 0.2,
      py::arg("outputscale") = 1.0, py::arg("noise_variance") = 0.01,
      "I(y_X; f) = ½ log det(I + K_X / σ_n²) in nats, the prior gain of observing the rows of X.");

  py::class_<gp::GaussianProcess>(m, "GaussianProcess",
                                  "Exact GP regression y = f(x) + ε, ε ~ N(0, noise_variance); "
                                  "add() is O(n²), predict() O(n² m).")
      .def(py::init([](const std::string& kernel, int dim, py::handle lengthscale,
                       double outputscale, double noise_variance, double prior_mean) {
             return gp::GaussianProcess(make_kernel(kernel, dim, lengthscale, outputscale),
                                        noise_variance, prior_mean);
           }),
           py::arg("kernel") = "rbf", py::arg("dim") = 1, py::arg("lengthscale") = 0.2,
           py::arg("outputscale") = 1.0, py::arg("noise_variance") = 0.01,
           py::arg("prior_mean") = 0.0,
           "An empty GP; lengthscale is one number or one per dimension; ValueError on "
           "non-positive or non-finite parameters.")
      .def(
          "add",
          [](gp::GaussianProcess& g, const Array& x, py::handle y) {
            // Every point and value is checked before the first is added, and several points
            // go into a copy that replaces the GP only once all are in: a refused call leaves
            // the GP as it was.
            const Eigen::MatrixXd X = points(x, g.dim(), "x");
            const auto one = scalar(y);
            const Eigen::VectorXd Y = one ? Eigen::VectorXd::Constant(1, *one)
                                          : numbers(y, "y", "a number or one number per point");
            if (Y.size() != X.rows())
              throw UsageError("y: " + std::to_string(Y.size()) + " values for " +
                               std::to_string(X.rows()) + " points");
            for (Eigen::Index i = 0; i < Y.size(); ++i)
              if (!std::isfinite(Y[i]))
                throw UsageError("y[" + std::to_string(i) + "] = " + core::format_double(Y[i]) +
                                 ": expected a finite number");
            if (X.rows() == 1) {
              g.add(X.row(0).transpose(), Y[0]);
              return;
            }
            gp::GaussianProcess next = g;
            next.reserve(next.size() + X.rows());
            for (Eigen::Index i = 0; i < X.rows(); ++i) next.add(X.row(i).transpose(), Y[i]);
            g = std::move(next);
          },
          py::arg("x"), py::arg("y"),
          "Appends observations: one point (d,) and a number, or points (n, d) and y (n,); "
          "all or none (ValueError naming the first bad value).")
      .def(
          "predict",
          [](const gp::GaussianProcess& g, const Array& X, bool include_noise) {
            const gp::Prediction p = g.predict(points(X, g.dim(), "X"));
            return py::make_tuple(p.mean,
                                  include_noise ? p.predictive_variance : p.latent_variance);
          },
          py::arg("X"), py::arg("include_noise") = false,
          "(mean, var) at the rows of X; var is the latent σ²(x), or σ²(x) + σ_n² with "
          "include_noise.")
      .def(
          "fit_hyperparameters",
          [](gp::GaussianProcess& g, int restarts, std::uint64_t seed, bool fit_noise) {
            if (g.size() < 1) throw UsageError("fit_hyperparameters: the GP holds no data");
            gp::FitOptions o;
            o.restarts = restarts;
            o.seed = seed;
            o.fit_noise = fit_noise;
            const gp::FitResult r = gp::fit_hyperparameters(
                g.hyperparameters(), Eigen::MatrixXd(g.inputs()), Eigen::VectorXd(g.targets()), o);
            g.set_hyperparameters(r.hyperparameters);
            py::dict d = kernel_dict(r.hyperparameters.kernel);
            d["noise_variance"] = r.hyperparameters.noise_variance;
            d["log_likelihood"] = r.log_likelihood;
            return d;
          },
          py::arg("restarts") = 5, py::arg("seed") = 0, py::arg("fit_noise") = true,
          "Maximises the log marginal likelihood (L-BFGS from the current values plus `restarts` "
          "random starts), sets the result and returns it; RuntimeError if no start succeeds.")
      .def("log_marginal_likelihood", &gp::GaussianProcess::log_marginal_likelihood,
           "log p(y | X, θ) of the data held.")
      .def_property_readonly("size", &gp::GaussianProcess::size, "Observations held.")
      .def_property_readonly("dim", &gp::GaussianProcess::dim, "Input dimension d.")
      .def_property_readonly("noise_variance", &gp::GaussianProcess::noise_variance,
                             "σ_n², the observation-noise variance.")
      .def_property_readonly(
          "kernel", [](const gp::GaussianProcess& g) { return kernel_dict(g.kernel()); },
          "The kernel's name, lengthscales and outputscale.")
      .def_property_readonly(
          "inputs", [](const gp::GaussianProcess& g) { return Eigen::MatrixXd(g.inputs()); },
          "The inputs held (n × d, a copy).")
      .def_property_readonly(
          "targets", [](const gp::GaussianProcess& g) { return Eigen::VectorXd(g.targets()); },
          "The targets held (n, a copy).");
}

}  // namespace maxinfo::python
