// GP regression through the library: three observations, then the posterior at two points,
// checked against the closed form μ = kᵀ(K + σ²I)⁻¹y, σ² = k(x,x) − kᵀ(K + σ²I)⁻¹k
// (docs/theory.md §3). Eigen storage crosses the library boundary both ways here, which is what
// breaks when a consumer's alignment ABI differs from the library's (docs/library.md).
#include <cmath>
#include <cstdio>

#include <maxinfo/gp/gaussian_process.hpp>
#include <maxinfo/gp/kernel.hpp>

int main() {
  namespace gp = maxinfo::gp;
  const gp::Kernel kernel = gp::Kernel::isotropic(gp::KernelType::rbf, 1, 0.3, 1.0);
  const double noise = 0.01;
  gp::GaussianProcess model(kernel, noise);
  Eigen::MatrixXd X(3, 1);
  X << 0.1, 0.5, 0.9;
  const Eigen::Vector3d y(0.2, -0.4, 0.7);
  for (int i = 0; i < 3; ++i) model.add(X.row(i).transpose(), y(i));

  Eigen::MatrixXd Xs(2, 1);
  Xs << 0.3, 0.75;
  const gp::Prediction p = model.predict(Xs);

  // The closed form, computed here with the RBF formula written out.
  auto k = [](double a, double b) { return std::exp(-0.5 * (a - b) * (a - b) / (0.3 * 0.3)); };
  Eigen::Matrix3d K;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) K(i, j) = k(X(i, 0), X(j, 0)) + (i == j ? noise : 0.0);
  double worst = 0.0;
  for (int s = 0; s < 2; ++s) {
    Eigen::Vector3d ks;
    for (int i = 0; i < 3; ++i) ks(i) = k(Xs(s, 0), X(i, 0));
    const double mean = ks.dot(K.ldlt().solve(y));
    const double var = 1.0 - ks.dot(K.ldlt().solve(ks));
    std::printf("x = %.2f: mean %.12f (closed form %.12f), variance %.12f (%.12f)\n", Xs(s, 0),
                p.mean(s), mean, p.latent_variance(s), var);
    worst = std::fmax(worst,
                      std::fmax(std::abs(p.mean(s) - mean), std::abs(p.latent_variance(s) - var)));
  }
  return worst < 1e-12 ? 0 : 1;
}
