// What Eigen's Levenberg–Marquardt (unsupported/Eigen/NonLinearOptimization) asks of a functor:
// its scalar, vector and Jacobian types, here of sizes known only at run time.
#pragma once

#include <Eigen/Core>

namespace mjm {

struct DynamicSizeLmFunctor {
  using Scalar = double;
  using InputType = Eigen::VectorXd;
  using ValueType = Eigen::VectorXd;
  using JacobianType = Eigen::MatrixXd;
  enum { InputsAtCompileTime = Eigen::Dynamic, ValuesAtCompileTime = Eigen::Dynamic };
};

}  // namespace mjm
