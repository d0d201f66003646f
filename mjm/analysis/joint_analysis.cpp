#include "mjm/analysis/joint_analysis.hpp"

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <stdexcept>

#include "mjm/core/dynamics.hpp"
#include "tissues/muscle.hpp"

namespace mjm {

namespace {

// Elements whose stiffness links join a and b.
std::vector<int> Joining(const Model& m, int a, int b) {
  std::vector<int> out;
  std::vector<StiffnessLink> links;
  for (size_t e = 0; e < m.elements.size(); ++e) {
    links.clear();
    m.elements[e]->StiffnessLinks(m, links);
    for (const auto& l : links)
      if ((l.body_a == a && l.body_b == b) || (l.body_a == b && l.body_b == a)) {
        out.push_back(static_cast<int>(e));
        break;
      }
  }
  return out;
}

// Moves body b of d rigidly by δp_W and δθ_W about O and adds δv_W, δω_W to its twist about O.
void Perturb(BodyKinematics& k, const Vec3& O, const Vec3& dp, const Vec3& dth, const Vec3& dv,
             const Vec3& dw) {
  const Quat dq = QuatFromRotationVector(dth);
  k.p_WBcm = O + dq * (k.p_WBcm - O) + dp;
  k.q_WB = (dq * k.q_WB).normalized();
  k.R_WB = k.q_WB.toRotationMatrix();
  k.v_WBcm += dv + dw.cross(k.p_WBcm - O);
  k.w_WB += dw;
}

// Wrench [F; M_O] in F on body b from the given elements, with b's kinematics replaced.
Vec6 WrenchOnB(const Model& m, Data& d, const std::vector<int>& els, const JointFrame& j,
               const BodyKinematics& kb) {
  d.kin[j.body_b] = kb;
  for (auto& w : d.wrench) w.Clear();
  const double* xe = d.x.data() + m.num_body_states;
  double* xedot = d.xdot.data() + m.num_body_states;
  for (int e : els)
    m.elements[e]->Apply(m, d, xe + m.element_state_offset[e], xedot + m.element_state_offset[e],
                         d.element_out.data() + m.element_output_offset[e]);
  Vec3 F = Vec3::Zero(), T = Vec3::Zero();
  for (int c = 0; c < kNumCategories; ++c) {
    F += d.wrench[j.body_b].f_W[c];
    T += d.wrench[j.body_b].t_W[c];
  }
  const Vec3 M_O = T + (kb.p_WBcm - j.p_WO).cross(F);
  Vec6 W;
  W << j.R_WF.transpose() * F, j.R_WF.transpose() * M_O;
  return W;
}

}  // namespace

JointStiffness LinearizeJoint(const Model& m, const Data& data, const JointFrame& j, double h_lin,
                              double h_rot) {
  if (j.body_a < 0 || j.body_b < 0 || j.body_a == j.body_b)
    throw std::invalid_argument("joint analysis needs two different bodies");
  JointStiffness out;
  const std::vector<int> els = Joining(m, j.body_a, j.body_b);
  for (int e : els) out.elements.push_back(m.elements[e]->name());
  Data d = data;  // scratch copy: only body b's kinematics change
  const BodyKinematics kb0 = data.kin[j.body_b];
  for (int col = 0; col < 6; ++col) {
    const double h = col < 3 ? h_lin : h_rot;
    Vec3 e = Vec3::Zero();
    e[col % 3] = 1;
    const Vec3 eW = j.R_WF * e;
    const Vec3 z = Vec3::Zero();
    for (int pass = 0; pass < 2; ++pass) {  // 0: displacement (K), 1: velocity (C)
      Vec6 Wp, Wm;
      for (int sgn : {+1, -1}) {
        BodyKinematics k = kb0;
        const Vec3 s = (sgn * h) * eW;
        if (pass == 0)
          Perturb(k, j.p_WO, col < 3 ? s : z, col < 3 ? z : s, z, z);
        else
          Perturb(k, j.p_WO, z, z, col < 3 ? s : z, col < 3 ? z : s);
        (sgn > 0 ? Wp : Wm) = WrenchOnB(m, d, els, j, k);
      }
      (pass == 0 ? out.K : out.C).col(col) = -(Wp - Wm) / (2 * h);
    }
  }
  return out;
}

Mat6 ShiftStiffness(const Mat6& K, const Vec3& rho) {
  // u_O = T u_ρ (δp_O = δp_ρ + [ρ]× δθ), W_ρ = S W_O (M_ρ = M_O − ρ × F)
  Mat6 T = Mat6::Identity(), S = Mat6::Identity();
  T.topRightCorner<3, 3>() = Skew(rho);
  S.bottomLeftCorner<3, 3>() = -Skew(rho);
  return S * K * T;
}

CentreOfStiffness FindCentreOfStiffness(const Mat6& K, const JointFrame& j) {
  // K_tθ(ρ) = K_tθ + K_tt [ρ]×: linear in ρ; 9 equations, 3 unknowns
  const Mat3 Ktt = K.topLeftCorner<3, 3>(), Ktr = K.topRightCorner<3, 3>();
  Eigen::Matrix<double, 9, 3> A;
  Eigen::Matrix<double, 9, 1> rhs;
  for (int k = 0; k < 3; ++k) {
    Vec3 e = Vec3::Zero();
    e[k] = 1;
    const Mat3 M = Ktt * Skew(e);
    A.col(k) = Eigen::Map<const Eigen::Matrix<double, 9, 1>>(M.data());
  }
  rhs = -Eigen::Map<const Eigen::Matrix<double, 9, 1>>(Ktr.data());
  CentreOfStiffness c;
  c.rho_F = A.colPivHouseholderQr().solve(rhs);
  c.p_W = j.p_WO + j.R_WF * c.rho_F;
  const Mat6 Kr = ShiftStiffness(K, c.rho_F);
  const double n0 = Ktr.norm();
  c.coupling_left = n0 > 0 ? Kr.topRightCorner<3, 3>().norm() / n0 : 0.0;
  c.K_tt = Kr.topLeftCorner<3, 3>();
  c.K_rr = Kr.bottomRightCorner<3, 3>();
  c.principal_tt =
      Eigen::SelfAdjointEigenSolver<Mat3>(0.5 * (c.K_tt + c.K_tt.transpose())).eigenvalues();
  c.principal_rr =
      Eigen::SelfAdjointEigenSolver<Mat3>(0.5 * (c.K_rr + c.K_rr.transpose())).eigenvalues();
  return c;
}

MuscleJointStiffness MuscleStiffness(const Model& m, const Data& data, const JointFrame& j,
                                     double h_lin, double h_rot) {
  MuscleJointStiffness out;
  std::vector<const HillMuscle*> mus;
  std::vector<int> idx;
  for (int e : Joining(m, j.body_a, j.body_b))
    if (const auto* hm = dynamic_cast<const HillMuscle*>(m.elements[e].get())) {
      mus.push_back(hm);
      idx.push_back(e);
      out.muscles.push_back(hm->name());
    }
  const int n = static_cast<int>(mus.size());
  out.B = Eigen::MatrixXd::Zero(n, 6);
  out.phi = Eigen::VectorXd::Zero(n);
  out.K_M = Eigen::VectorXd::Zero(n);
  if (n == 0) return out;
  Data d = data;
  const BodyKinematics kb0 = data.kin[j.body_b];
  // path lengths for a generalised displacement u (6) of b about O in F
  auto lengths = [&](const Vec6& u) {
    BodyKinematics k = kb0;
    Perturb(k, j.p_WO, j.R_WF * u.head<3>(), j.R_WF * u.tail<3>(), Vec3::Zero(), Vec3::Zero());
    d.kin[j.body_b] = k;
    Eigen::VectorXd L(n);
    for (int i = 0; i < n; ++i) {
      const int e = idx[i];
      // the muscle's first output channel is its path length
      m.elements[e]->Apply(m, d, d.x.data() + m.num_body_states + m.element_state_offset[e],
                           d.xdot.data() + m.num_body_states + m.element_state_offset[e],
                           d.element_out.data() + m.element_output_offset[e]);
      L[i] = d.element_out[m.element_output_offset[e]];
    }
    return L;
  };
  Vec6 hs;
  hs << h_lin, h_lin, h_lin, h_rot, h_rot, h_rot;
  const Eigen::VectorXd L0 = lengths(Vec6::Zero());
  for (int c = 0; c < 6; ++c) {
    Vec6 u = Vec6::Zero();
    u[c] = hs[c];
    out.B.col(c) = (lengths(u) - lengths(-u)) / (2 * hs[c]);
  }
  for (int i = 0; i < n; ++i) {
    const int o = m.element_output_offset[idx[i]];
    out.phi[i] = data.element_out[o + 6];  // force channel
    out.K_M[i] = mus[i]->params().srs_gamma * out.phi[i] / mus[i]->params().optimal_length;
  }
  // Γ_ij = Σ φ_m ∂²x_m/∂q_i∂q_j by central second differences
  for (int a = 0; a < 6; ++a)
    for (int b = a; b < 6; ++b) {
      Vec6 ua = Vec6::Zero(), ub = Vec6::Zero();
      ua[a] = hs[a];
      ub[b] = hs[b];
      Eigen::VectorXd d2;
      if (a == b)
        d2 = (lengths(ua) - 2 * L0 + lengths(-ua)) / (hs[a] * hs[a]);
      else
        d2 = (lengths(ua + ub) - lengths(ua - ub) - lengths(ub - ua) + lengths(-ua - ub)) /
             (4 * hs[a] * hs[b]);
      out.Gamma(a, b) = out.Gamma(b, a) = out.phi.dot(d2);
    }
  out.R = out.B.transpose() * out.K_M.asDiagonal() * out.B + out.Gamma;
  return out;
}

}  // namespace mjm
