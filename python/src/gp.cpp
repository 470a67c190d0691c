// maxinfo.gp: GaussianProcess, the kernels by name, information gain (docs/python.md).
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>

#include <cmath>

#include "convert.hpp"
#include "maxinfo/core/error.hpp"
#include "maxinfo/gp/gaussian_process.hpp"
#include "maxinfo/gp/information_gain.hpp"
#include "maxinfo/gp/likelihood.hpp"

namespace maxinfo::python {
namespace {

using RowMatrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A kernel from its name and parameters: lengthscale a number (isotropic) or one per dimension.
gp::Kernel make_kernel(const std::string& name, int dim, py::handle lengthscale,
                       double outputscale) {
  const gp::KernelType type = gp::parse_kernel_type(name);
  if (py::isinstance<py::float_>(lengthscale) || py::isinstance<py::int_>(lengthscale)) {
    if (dim < 1) throw UsageError("dim: expected an integer >= 1, got " + std::to_string(dim));
    return gp::Kernel::isotropic(type, dim, lengthscale.cast<double>(), outputscale);
  }
  const Eigen::VectorXd ls = lengthscale.cast<Eigen::VectorXd>();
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
            const Eigen::MatrixXd X = points(x, g.dim(), "x");
            Eigen::VectorXd Y;
            if (py::isinstance<py::float_>(y) || py::isinstance<py::int_>(y)) {
              Y = Eigen::VectorXd::Constant(1, y.cast<double>());
            } else {
              Y = y.cast<Eigen::VectorXd>();
            }
            if (Y.size() != X.rows())
              throw UsageError("y: " + std::to_string(Y.size()) + " values for " +
                               std::to_string(X.rows()) + " points");
            for (Eigen::Index i = 0; i < X.rows(); ++i) g.add(X.row(i).transpose(), Y[i]);
          },
          py::arg("x"), py::arg("y"),
          "Appends observations: one point (d,) and a number, or points (n, d) and y (n,).")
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
