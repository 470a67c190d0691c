// Random problems shared by the gp tests.
#pragma once

#include <Eigen/Dense>

#include "maxinfo/core/rng.hpp"

namespace maxinfo::gp::testing {

/// n × d matrix of uniform points in [0, 1)^d.
inline Eigen::MatrixXd uniform_points(Eigen::Index n, Eigen::Index d, core::Rng& rng) {
  Eigen::MatrixXd X(n, d);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < d; ++j) X(i, j) = core::uniform01(rng);
  return X;
}

/// Vector of n standard normals.
inline Eigen::VectorXd normals(Eigen::Index n, core::Rng& rng) {
  Eigen::VectorXd v(n);
  for (Eigen::Index i = 0; i < n; ++i) v[i] = core::standard_normal(rng);
  return v;
}

}  // namespace maxinfo::gp::testing
