#include "tissues/linear_bushing.hpp"

#include <Eigen/Eigenvalues>
#include <stdexcept>

namespace mjm {

namespace {
void CheckSymmetricPsd(const Mat6& m, const char* what) {
  if (!m.allFinite()) throw std::invalid_argument(std::string(what) + " has non-finite entries");
  if (!m.isApprox(m.transpose(), 1e-12) && (m - m.transpose()).norm() > 1e-12 * (1 + m.norm()))
    throw std::invalid_argument(std::string(what) + " must be symmetric");
  Eigen::SelfAdjointEigenSolver<Mat6> es(m, Eigen::EigenvaluesOnly);
  if (es.eigenvalues()(0) < -1e-12 * (1 + es.eigenvalues().cwiseAbs().maxCoeff()))
    throw std::invalid_argument(std::string(what) + " must be positive semi-definite");
}
double MaxEigen(const Mat3& m) {
  Eigen::SelfAdjointEigenSolver<Mat3> es(m, Eigen::EigenvaluesOnly);
  return std::max(0.0, es.eigenvalues()(2));
}
}  // namespace

LinearBushing::LinearBushing(std::string name, const Model& model, int body_a, const Vec3& p_AoFo_A,
                             const Quat& q_AF, int body_b, const Vec3& p_BoMo_B, const Quat& q_BM,
                             const Mat6& stiffness, const Mat6& damping)
    : ForceElement(std::move(name)), a_(body_a), b_(body_b), k_(stiffness), c_(damping) {
  if (body_a == body_b) throw std::invalid_argument("both frames on the same body");
  CheckSymmetricPsd(stiffness, "stiffness");
  CheckSymmetricPsd(damping, "damping");
  r_aF_ = p_AoFo_A - model.bodies.at(body_a).p_BoBcm_B;
  r_bM_ = p_BoMo_B - model.bodies.at(body_b).p_BoBcm_B;
  R_AF_ = q_AF.normalized().toRotationMatrix();
  R_BM_ = q_BM.normalized().toRotationMatrix();
}

ElementEnergy LinearBushing::Apply(const Model&, Data& data, const double*, double*,
                                   double* out) const {
  const BodyKinematics& ka = data.kin[a_];
  const BodyKinematics& kb = data.kin[b_];
  const Mat3 R_WF = ka.R_WB * R_AF_;
  const Mat3 R_WM = kb.R_WB * R_BM_;
  const Vec3 p_WFo = ka.PointW(r_aF_), p_WMo = kb.PointW(r_bM_);
  const Vec3 r_W = p_WMo - p_WFo;
  const Mat3 R_FM = R_WF.transpose() * R_WM;
  const Vec3 theta = RotationVectorFromQuat(Quat(R_FM));
  const Mat3 Jinv = LeftJacobianInverse(theta);
  Vec6 u, udot;
  u << R_WF.transpose() * r_W, theta;
  // u̇: ḋ = R_WFᵀ(v_Mo − v_Fo − ω_A × r), θ̇ = J_l⁻¹ R_WFᵀ(ω_B − ω_A)
  const Vec3 v_rel = kb.PointVelocityW(r_bM_) - ka.PointVelocityW(r_aF_) - ka.w_WB.cross(r_W);
  udot << R_WF.transpose() * v_rel, Jinv * (R_WF.transpose() * (kb.w_WB - ka.w_WB));
  const Vec6 f_el = k_ * u, f_d = c_ * udot;
  // Wrenches: on B, −F at Mo and −τ; on A, +F at Mo and +τ (F = R_WF f_d, τ = R_WF J⁻ᵀ f_θ).
  auto apply = [&](const Vec6& f, WrenchCategory cat) {
    const Vec3 F_W = R_WF * f.head<3>();
    const Vec3 T_W = R_WF * (Jinv.transpose() * f.tail<3>());
    data.AddForce(b_, cat, -F_W, p_WMo);
    data.AddTorque(b_, cat, -T_W);
    data.AddForce(a_, cat, F_W, p_WMo);
    data.AddTorque(a_, cat, T_W);
  };
  apply(f_el, kTissue);
  apply(f_d, kDamping);
  const Vec6 f = f_el + f_d;
  for (int i = 0; i < 6; ++i) out[i] = u[i];
  for (int i = 0; i < 6; ++i) out[6 + i] = -f[i];  // generalised force on B, in F
  out[12] = f.dot(udot);
  return {0.5 * u.dot(f_el), udot.dot(f_d)};
}

void LinearBushing::StiffnessLinks(const Model&, std::vector<StiffnessLink>& links) const {
  StiffnessLink l;
  l.body_a = a_;
  l.body_b = b_;
  l.r_a = r_aF_;
  l.r_b = r_bM_;
  l.k = MaxEigen(k_.topLeftCorner<3, 3>());
  l.c = MaxEigen(c_.topLeftCorner<3, 3>());
  l.k_rot = MaxEigen(k_.bottomRightCorner<3, 3>());
  l.c_rot = MaxEigen(c_.bottomRightCorner<3, 3>());
  links.push_back(l);
}

}  // namespace mjm
