#pragma once

// dm_control's reward shaping function `rewards.tolerance` (dm_control/utils/rewards.py).

#include <string>
#include <string_view>

namespace maxinfo::deep {

// The shapes tolerance() can use outside the bounds.
enum class Sigmoid {
  gaussian,
  hyperbolic,
  long_tail,
  reciprocal,
  cosine,
  linear,
  quadratic,
  tanh_squared
};

// The sigmoid named by text ("gaussian", ..., "tanh_squared"); UsageError listing the names.
Sigmoid sigmoid_from_name(std::string_view text);

// The name of s, as sigmoid_from_name() accepts it.
std::string sigmoid_name(Sigmoid s);

// The sigmoid at distance d >= 0 (in margins) with value value_at_1 at d = 1; value_at_1 must be
// in (0, 1), or in [0, 1) for cosine, linear and quadratic (UsageError otherwise).
double sigmoid_value(double d, double value_at_1, Sigmoid s);

// 1 when lower <= x <= upper; outside, 0 if margin == 0, else sigmoid(distance / margin) with
// value_at_margin at distance == margin; lower <= upper and margin >= 0 (UsageError otherwise).
double tolerance(double x, double lower, double upper, double margin = 0.0,
                 Sigmoid sigmoid = Sigmoid::gaussian, double value_at_margin = 0.1);

}  // namespace maxinfo::deep
