#include "tissues/linear_bushing.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace mjm {

void CheckSymmetricPsd(const Mat6& m, const char* what) {
  if (!m.allFinite()) throw std::invalid_argument(std::string(what) + " has non-finite entries");
  if ((m - m.transpose()).norm() > 1e-12 * (1 + m.norm()))
    throw std::invalid_argument(std::string(what) + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat6> es(m, Eigen::EigenvaluesOnly);
  if (es.eigenvalues()(0) < -1e-12 * (1 + es.eigenvalues().cwiseAbs().maxCoeff()))
    throw std::invalid_argument(std::string(what) + " must be positive semi-definite");
}

double MaxEigen3(const Mat3& m) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(m, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(2));
}

std::vector<std::string> BushingOutputNames() {
  return {"dx", "dy", "dz", "rx", "ry", "rz", "fx", "fy", "fz", "mx", "my", "mz", "power"};
}

void WriteBushingOutputs(const Vec6& u, const Vec6& f, double power, double* out) {
  for (int i = 0; i < 6; ++i) out[i] = u[i];
  for (int i = 0; i < 6; ++i) out[6 + i] = -f[i];  // generalised force on B, in F
  out[12] = power;
}

LinearBushing::LinearBushing(std::string name, const Model& model, int body_a, const Vec3& p_AoFo_A,
                             const Quat& q_AF, int body_b, const Vec3& p_BoMo_B, const Quat& q_BM,
                             const Mat6& stiffness, const Mat6& damping)
    : ForceElement(std::move(name)),
      frames_(model, body_a, p_AoFo_A, q_AF, body_b, p_BoMo_B, q_BM),
      k_(stiffness),
      c_(damping) {
  CheckSymmetricPsd(stiffness, "stiffness");
  CheckSymmetricPsd(damping, "damping");
}

std::vector<std::string> LinearBushing::OutputNames() const {
  return BushingOutputNames();
}

ElementEnergy LinearBushing::Apply(const Model&, Data& data, const double*, double*,
                                   double* out) const {
  const BushingFrames::State s = frames_.Evaluate(data);
  const Vec6 f_el = k_ * s.u, f_d = c_ * s.udot;
  frames_.Apply(data, s, f_el, kTissue);
  frames_.Apply(data, s, f_d, kDamping);
  const Vec6 f = f_el + f_d;
  WriteBushingOutputs(s.u, f, f.dot(s.udot), out);
  return {0.5 * s.u.dot(f_el), s.udot.dot(f_d), 0.0};
}

void LinearBushing::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  StiffnessLink l = frames_.Link();
  l.k = MaxEigen3(k_.topLeftCorner<3, 3>());
  l.c = MaxEigen3(c_.topLeftCorner<3, 3>());
  l.k_rot = MaxEigen3(k_.bottomRightCorner<3, 3>());
  l.c_rot = MaxEigen3(c_.bottomRightCorner<3, 3>());
  links.push_back(l);
}

}  // namespace mjm
