#include "tissues/bushing_frames.hpp"

#include <stdexcept>

namespace mjm {

BushingFrames::BushingFrames(const Model& model, int body_a, const Vec3& p_AoFo_A, const Quat& q_AF,
                             int body_b, const Vec3& p_BoMo_B, const Quat& q_BM)
    : a(body_a), b(body_b) {
  if (body_a == body_b) throw std::invalid_argument("both frames on the same body");
  r_aF = p_AoFo_A - model.bodies.at(body_a).p_BoBcm_B;
  r_bM = p_BoMo_B - model.bodies.at(body_b).p_BoBcm_B;
  R_AF = q_AF.normalized().toRotationMatrix();
  R_BM = q_BM.normalized().toRotationMatrix();
}

BushingFrames::State BushingFrames::Evaluate(const Data& data) const {
  const BodyKinematics& ka = data.kin[a];
  const BodyKinematics& kb = data.kin[b];
  State s;
  s.R_WF = ka.R_WB * R_AF;
  const Mat3 R_WM = kb.R_WB * R_BM;
  const Vec3 p_WFo = ka.PointW(r_aF);
  s.p_WMo = kb.PointW(r_bM);
  const Vec3 r_W = s.p_WMo - p_WFo;
  const Vec3 theta = RotationVectorFromQuat(Quat(s.R_WF.transpose() * R_WM));
  s.Jinv = LeftJacobianInverse(theta);
  s.u << s.R_WF.transpose() * r_W, theta;
  // ḋ = R_WFᵀ(v_Mo − v_Fo − ω_A × r), θ̇ = J_l⁻¹ R_WFᵀ(ω_B − ω_A)
  const Vec3 v_rel = kb.PointVelocityW(r_bM) - ka.PointVelocityW(r_aF) - ka.w_WB.cross(r_W);
  s.udot << s.R_WF.transpose() * v_rel, s.Jinv * (s.R_WF.transpose() * (kb.w_WB - ka.w_WB));
  return s;
}

void BushingFrames::Apply(Data& data, const State& s, const Vec6& f, WrenchCategory c) const {
  const Vec3 F_W = s.R_WF * f.head<3>();
  const Vec3 T_W = s.R_WF * (s.Jinv.transpose() * f.tail<3>());
  data.AddForce(b, c, -F_W, s.p_WMo);
  data.AddTorque(b, c, -T_W);
  data.AddForce(a, c, F_W, s.p_WMo);
  data.AddTorque(a, c, T_W);
}

StiffnessLink BushingFrames::Link() const {
  StiffnessLink l;
  l.body_a = a;
  l.body_b = b;
  l.r_a = r_aF;
  l.r_b = r_bM;
  return l;
}

}  // namespace mjm
