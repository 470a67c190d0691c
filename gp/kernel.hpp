// Stationary covariance kernels (RBF and Matérn, ARD) with log-space hyperparameters.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

namespace maxinfo::gp {

/// The kernel families; names in configs are "rbf", "matern12", "matern32", "matern52".
enum class KernelType { rbf, matern12, matern32, matern52 };

/// Parses a kernel name; an unknown name throws UsageError listing the valid ones.
KernelType parse_kernel_type(const std::string& name);
/// The config name of a kernel family.
std::string kernel_type_name(KernelType type);
/// Every valid kernel name, in a stable order.
std::vector<std::string> kernel_type_names();

/// k(x, x') = s² · g(r), r = ‖(x − x') / ℓ‖ with ARD lengthscales ℓ and outputscale s².
/// Points are the ROWS of a matrix (n × d). Log-space parameters: [log ℓ_1..log ℓ_d, log s²].
class Kernel {
 public:
  /// A kernel of the given family in d = lengthscales.size() dimensions; throws UsageError on d = 0
  /// or a non-positive or non-finite lengthscale or outputscale.
  Kernel(KernelType type, Eigen::VectorXd lengthscales, double outputscale);
  /// An isotropic kernel in d = dim dimensions (every lengthscale equal); dim < 1: UsageError.
  static Kernel isotropic(KernelType type, int dim, double lengthscale, double outputscale);

  /// The kernel family.
  KernelType type() const { return type_; }
  /// The input dimension d.
  int dim() const { return static_cast<int>(lengthscales_.size()); }
  /// The ARD lengthscales ℓ (size d).
  const Eigen::VectorXd& lengthscales() const { return lengthscales_; }
  /// The outputscale s² (the prior variance k(x, x)).
  double outputscale() const { return outputscale_; }

  /// Number of log-space parameters: d + 1.
  int num_params() const { return dim() + 1; }
  /// [log ℓ_1..log ℓ_d, log s²].
  Eigen::VectorXd log_params() const;
  /// Sets the parameters from their logs; throws UsageError on a wrong size or a non-finite entry.
  void set_log_params(const Eigen::VectorXd& log_params);

  /// k(x, x') for two points of length d.
  double operator()(const Eigen::Ref<const Eigen::VectorXd>& x,
                    const Eigen::Ref<const Eigen::VectorXd>& y) const;
  /// K(A, B): |A| × |B| matrix of covariances between the rows of A and B.
  Eigen::MatrixXd matrix(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B) const;
  /// K(A, A), symmetric.
  Eigen::MatrixXd matrix(const Eigen::MatrixXd& A) const;
  /// Writes the lower triangle (with the diagonal) of K(A, A) into out, resized to |A| × |A|
  /// only if needed; the strict upper triangle is left as it was. For in-place factorisation.
  void lower_matrix(const Eigen::MatrixXd& A, Eigen::MatrixXd& out) const;
  /// Writes k(A_i, x) for every row i of A into out (length |A|); no allocation.
  void column(const Eigen::MatrixXd& A, const Eigen::Ref<const Eigen::VectorXd>& x,
              Eigen::Ref<Eigen::VectorXd> out) const;
  /// out (d × |A|, resized only if needed) gets ∂k(x, A_i)/∂x in column i, for every row A_i.
  /// The Matérn-½ kernel is not differentiable at r = 0 (a cusp); its gradient there is defined
  /// as 0, the midpoint of the one-sided derivatives.
  void input_gradient(const Eigen::Ref<const Eigen::VectorXd>& x, const Eigen::MatrixXd& A,
                      Eigen::MatrixXd& out) const;
  /// k(x, x) = s² for every stationary kernel here.
  double diagonal() const { return outputscale_; }

  /// ∂K(X, X)/∂θ_j for each log-space parameter θ_j (for tests and small problems).
  std::vector<Eigen::MatrixXd> gradient_matrices(const Eigen::MatrixXd& X) const;
  /// grad_j += Σ_ab W_ab ∂K_ab/∂θ_j for a SYMMETRIC W, reading only its lower triangle, without
  /// forming the derivative matrices (O(n² d)).
  void accumulate_gradient(const Eigen::MatrixXd& X, const Eigen::MatrixXd& W,
                           Eigen::Ref<Eigen::VectorXd> grad) const;

  /// One-line description, e.g. "matern52(lengthscales=[0.3, 0.5], outputscale=1)".
  std::string describe() const;

 private:
  // g(r) and, for ∂/∂log ℓ_k, h(r) with ∂k/∂log ℓ_k = s² h(r) (Δ_k / ℓ_k)². Since
  // h = −g'(r)/r, the same h gives the input gradient ∂k/∂x_k = −s² h(r) Δ_k / ℓ_k².
  double shape(double r2) const;
  double lengthscale_factor(double r2) const;

  KernelType type_;
  Eigen::VectorXd lengthscales_;
  Eigen::VectorXd inv_lengthscales_;
  double outputscale_;
};

}  // namespace maxinfo::gp
