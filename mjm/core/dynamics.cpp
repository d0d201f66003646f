#include "mjm/core/dynamics.hpp"

#include <algorithm>
#include <chrono>

#include "mjm/core/body_state.hpp"

namespace mjm {

namespace {

// Value, rate and second rate of one prescribed coordinate; x0, v0: initial values.
void PrescribedCoordinate(const PrescribedAxis& ax, double t, double x0, double v0, double& x,
                          double& v, double& a) {
  if (!ax.f) {
    x = x0;
    v = 0;
    a = 0;
    return;
  }
  switch (ax.kind) {
    case PrescribedKind::kPosition:  // displacement from the initial value
      x = x0 + ax.f->Value(t);
      v = ax.f->D1(t);
      a = ax.f->D2(t);
      return;
    case PrescribedKind::kVelocity:
      x = x0 + ax.f->Int1(t);
      v = ax.f->Value(t);
      a = ax.f->D1(t);
      return;
    case PrescribedKind::kAcceleration:
      x = x0 + v0 * t + ax.f->Int2(t);
      v = v0 + ax.f->Int1(t);
      a = ax.f->Value(t);
      return;
  }
}

// Kinematics of a prescribed body. Rotation: R_WB = R_WB0 Rx(α) Ry(β) Rz(γ); with the
// partial frames E1 = R0 x̂, E2 = R0 Rx ŷ, E3 = R0 Rx Ry ẑ the angular velocity is
// ω = α̇ E1 + β̇ E2 + γ̇ E3 and ω̇ = Σ q̈ E + (α̇E1) × β̇E2 + (α̇E1 + β̇E2) × γ̇E3.
void PrescribedKinematics(const Body& b, double t, BodyKinematics& k) {
  Vec3 p, v, a, q, qd, qdd;
  for (int i = 0; i < 3; ++i) {
    const double v0 = (b.motion[i].kind == PrescribedKind::kAcceleration) ? b.v_WBo0[i] : 0.0;
    PrescribedCoordinate(b.motion[i], t, b.p_WBo0[i], v0, p[i], v[i], a[i]);
  }
  for (int i = 0; i < 3; ++i)
    PrescribedCoordinate(b.motion[3 + i], t, 0.0, 0.0, q[i], qd[i], qdd[i]);
  const Mat3 R0 = b.q_WB0.toRotationMatrix();
  const Mat3 Rx = Eigen::AngleAxisd(q[0], Vec3::UnitX()).toRotationMatrix();
  const Mat3 Ry = Eigen::AngleAxisd(q[1], Vec3::UnitY()).toRotationMatrix();
  const Mat3 Rz = Eigen::AngleAxisd(q[2], Vec3::UnitZ()).toRotationMatrix();
  const Vec3 E1 = R0 * Vec3::UnitX();
  const Vec3 E2 = R0 * Rx * Vec3::UnitY();
  const Vec3 E3 = R0 * Rx * Ry * Vec3::UnitZ();
  const Vec3 w1 = qd[0] * E1, w2 = qd[1] * E2, w3 = qd[2] * E3;
  k.R_WB = R0 * Rx * Ry * Rz;
  k.q_WB = Quat(k.R_WB);
  k.w_WB = w1 + w2 + w3;
  k.alpha_WB = qdd[0] * E1 + qdd[1] * E2 + qdd[2] * E3 + w1.cross(w2) + (w1 + w2).cross(w3);
  const Vec3 r = k.R_WB * b.p_BoBcm_B;
  k.p_WBcm = p + r;
  k.v_WBcm = v + k.w_WB.cross(r);
  k.a_WBcm = a + k.alpha_WB.cross(r) + k.w_WB.cross(k.w_WB.cross(r));
}

}  // namespace

void UpdateKinematics(const Model& model, Data& data, double t, const Eigen::VectorXd& x) {
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    BodyKinematics& k = data.kin[i];
    switch (b.kind) {
      case BodyKind::kFree: {
        const auto s = StateOf(x, b);
        k.p_WBcm = s.p_WBcm();
        k.q_WB = s.q_WB().normalized();
        k.R_WB = k.q_WB.toRotationMatrix();
        k.v_WBcm = s.v_WBcm();
        k.w_WB = k.R_WB * s.w_B();
        break;
      }
      case BodyKind::kFixed:
        k.q_WB = b.q_WB0;
        k.R_WB = b.q_WB0.toRotationMatrix();
        k.p_WBcm = b.p_WBo0 + k.R_WB * b.p_BoBcm_B;
        k.v_WBcm.setZero();
        k.w_WB.setZero();
        k.a_WBcm.setZero();
        k.alpha_WB.setZero();
        break;
      case BodyKind::kPrescribed:
        PrescribedKinematics(b, t, k);
        break;
    }
  }
}

void InitializeState(const Model& model, Data& data) {
  data.t = 0;
  data.x.setZero();
  std::fill(data.element_discrete.begin(), data.element_discrete.end(), 0.0);
  data.events.clear();
  for (const Body& b : model.bodies) {
    if (b.kind != BodyKind::kFree) continue;
    const auto s = StateOf(data.x, b);
    const Mat3 R = b.q_WB0.toRotationMatrix();
    const Vec3 r = R * b.p_BoBcm_B;
    s.p_WBcm() = b.p_WBo0 + r;
    s.set_q_WB(b.q_WB0.normalized());
    s.v_WBcm() = b.v_WBo0 + b.w_WB0.cross(r);
    s.w_B() = R.transpose() * b.w_WB0;
  }
  for (size_t e = 0; e < model.elements.size(); ++e)
    model.elements[e]->InitialStates(data.x.data() + model.num_body_states +
                                     model.element_state_offset[e]);
  Evaluate(model, data, 0.0, data.x, data.xdot);
}

namespace {

using Clock = std::chrono::steady_clock;

// The profiler of one evaluation, outside the physics: it decides whether this evaluation is
// timed (all that cost more than ~20 µs, of cheaper ones every `every`-th) and, at its end,
// books the evaluation and its stages weighted by the evaluations it stands for.
class EvaluationTimer {
 public:
  explicit EvaluationTimer(StageProfile& p) : p_(p) {
    p_.timing = p_.every > 0 && (++p_.evaluations, --p_.countdown <= 0);
    if (p_.timing) t_start_ = Clock::now();
  }
  ~EvaluationTimer() {
    if (!p_.timing) return;
    const double took = std::chrono::duration<double>(Clock::now() - t_start_).count();
    // the reads inside this evaluation: start and end, and two per stage timed
    const double net = std::max(0.0, took - p_.clock_cost * 2 * (1 + stages_));
    // a sampled evaluation stands for `period` cheap ones; one that took longer than a cheap
    // one can (preempted by the OS) would multiply the interruption: it counts at most as
    // 20 µs, its parts scaled alike
    const double w = p_.period * (p_.period > 1 && net > 20e-6 ? 20e-6 / net : 1.0);
    p_.evaluate += w * net;
    p_.tissues += w * p_.pending_tissues;
    p_.contact += w * p_.pending_contact;
    p_.contact_detection += w * p_.pending_detection;
    p_.pending_tissues = p_.pending_contact = p_.pending_detection = 0;
    ++p_.timed;
    p_.timing = false;
    p_.period = p_.countdown = took > 20e-6 ? 1 : p_.every;  // [s]: costly ones all timed
  }
  // Times the enclosing scope into *pending [s] when this evaluation is timed.
  class Stage {
   public:
    Stage(EvaluationTimer& t, double* pending)
        : p_(t.p_), pending_(t.p_.timing ? pending : nullptr) {
      if (pending_) ++t.stages_, t0_ = Clock::now();
    }
    ~Stage() {
      if (pending_)
        *pending_ += std::max(
            0.0, std::chrono::duration<double>(Clock::now() - t0_).count() - p_.clock_cost);
    }

   private:
    const StageProfile& p_;
    double* pending_;
    Clock::time_point t0_;
  };

 private:
  StageProfile& p_;
  Clock::time_point t_start_;
  int stages_ = 0;
};

// Stage 2: the force elements [begin, end) add their wrenches, write their outputs and state
// rates; their dissipated and active powers are summed in element order.
// The run's elements' Prepare on the data's worker threads (each item writes only its own
// element's scratch), when there is a pool and more than one element that prepares.
struct PrepareJob {
  const Model* model;
  const Data* data;
  int begin;
  static void Item(void* self, int i) {
    const auto* j = static_cast<const PrepareJob*>(self);
    j->model->elements[j->begin + i]->Prepare(*j->model, *j->data);
  }
};
bool SharesPrepare(const Model& model, const Data& data, const Model::ElementRun& run) {
  const WorkerPool* pool = data.workers.pool;
  return pool && pool->threads() > 1 && run.end - run.begin > 1 &&
         model.elements[run.begin]->HasPrepare();
}
void PrepareInParallel(const Model& model, const Data& data, const Model::ElementRun& run) {
  PrepareJob job{&model, &data, run.begin};
  data.workers.pool->For(run.end - run.begin, &PrepareJob::Item, &job);
}

void ApplyElements(const Model& model, Data& data, const Model::ElementRun& run,
                   const Eigen::VectorXd& x, Eigen::VectorXd& xdot, double& dissipation,
                   double& active_power) {
  const double* xe = x.data() + model.num_body_states;
  double* xedot = xdot.data() + model.num_body_states;
  for (int e = run.begin; e < run.end; ++e) {
    const int so = model.element_state_offset[e];
    data.element_energy[e] = model.elements[e]->Apply(
        model, data, xe + so, xedot + so, data.element_out.data() + model.element_output_offset[e]);
    dissipation += data.element_energy[e].dissipation;
    active_power += data.element_energy[e].active_power;
  }
}

}  // namespace

// ẋ = f(t, x) as a script of named stages, the profiler outside them:
//   1. kinematics of every body from x (free) or its motion (driven); accumulators cleared
//   2. force elements, in runs of one kind (tissues, contact pairs), each run timed apart
//   3. loads, gravity's power and the analyses' applied wrenches
//   4. Newton–Euler per free body; the power the driven bodies put in
void Evaluate(const Model& model, Data& data, double t, const Eigen::VectorXd& x,
              Eigen::VectorXd& xdot) {
  StageProfile& prof = data.profile;
  EvaluationTimer timer(prof);
  // 1. kinematics
  data.t_eval = t;
  UpdateKinematics(model, data, t, x);
  for (auto& w : data.wrench) w.Clear();

  // 2. force elements
  double dissipation = 0, active_power = 0;
  for (const Model::ElementRun& run : model.element_runs) {
    const EvaluationTimer::Stage stage(timer,
                                       run.contact ? &prof.pending_contact : &prof.pending_tissues);
    if (SharesPrepare(model, data, run)) {  // the pairs' detections, timed as one wall span
      const EvaluationTimer::Stage detection(timer, &prof.pending_detection);
      PrepareInParallel(model, data, run);
    }
    ApplyElements(model, data, run, x, xdot, dissipation, active_power);
  }

  // 3. loads and gravity (gravity acts on free bodies only; others are driven)
  double power_in = active_power;
  for (const Load& L : model.loads) {
    const BodyKinematics& k = data.kin[L.body];
    const Vec3 dir = L.direction_in_body ? Vec3(k.R_WB * L.direction) : L.direction;
    const double m = L.magnitude->Value(t);
    const bool free = model.bodies[L.body].kind == BodyKind::kFree;
    if (L.kind == Load::Kind::kForce) {
      const Vec3 p_BcmP_B = L.p_BoP_B - model.bodies[L.body].p_BoBcm_B;
      const Vec3 f = m * dir;
      data.AddForce(L.body, kLoadCat, f, k.PointW(p_BcmP_B));
      if (free) power_in += f.dot(k.PointVelocityW(p_BcmP_B));
    } else {
      data.AddTorque(L.body, kLoadCat, m * dir);
      if (free) power_in += m * dir.dot(k.w_WB);
    }
  }

  // analyses' applied wrenches (free bodies)
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    if (model.bodies[i].kind != BodyKind::kFree) continue;
    const Vec3& f = data.applied_f_W[i];
    const Vec3& tq = data.applied_t_W[i];
    if (f.isZero(0) && tq.isZero(0)) continue;
    data.wrench[i].f_W[kLoadCat] += f;
    data.wrench[i].t_W[kLoadCat] += tq;
    power_in += f.dot(data.kin[i].v_WBcm) + tq.dot(data.kin[i].w_WB);
  }

  // 4. Newton–Euler per free body; power delivered by driven bodies to the system
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    BodyKinematics& k = data.kin[i];
    const BodyWrench& w = data.wrench[i];
    if (b.kind != BodyKind::kFree) {
      // Elements push the driven body with F; the body does work −F·v on the elements.
      const Vec3 F = w.f_W[kTissue] + w.f_W[kDamping] + w.f_W[kContact];
      const Vec3 T = w.t_W[kTissue] + w.t_W[kDamping] + w.t_W[kContact];
      power_in -= F.dot(k.v_WBcm) + T.dot(k.w_WB);
      continue;
    }
    Vec3 F, T;
    NetWrench(model, data, static_cast<int>(i), F, T);
    power_in += b.mass * model.gravity.dot(k.v_WBcm);
    const auto s = StateOf(x, b);
    const auto rate = StateOf(xdot, b);
    const Vec3 wB = s.w_B();
    const Vec3 tB = k.R_WB.transpose() * T;
    const Vec3 wdotB = b.I_Bcm_B_inv * (tB - wB.cross(b.I_Bcm_B * wB));
    k.a_WBcm = F / b.mass;
    k.alpha_WB = k.R_WB * wdotB;
    // q̇ = ½ q ⊗ (0, ω_B), on the stored (not renormalised) quaternion
    const double qw = s.q_w();
    const Vec3 qv = s.q_vec();
    rate.p_WBcm() = s.v_WBcm();
    rate.q_w() = -0.5 * qv.dot(wB);
    rate.q_vec() = 0.5 * (qw * wB + qv.cross(wB));
    rate.v_WBcm() = k.a_WBcm;
    rate.w_B() = wdotB;
  }
  xdot[model.work_state] = power_in;
  xdot[model.dissipation_state] = dissipation;
  data.power_in = power_in;
}

double KineticEnergy(const Model& model, const Data& data) {
  double T = 0;
  for (size_t i = 0; i < model.bodies.size(); ++i) {
    const Body& b = model.bodies[i];
    if (b.kind != BodyKind::kFree) continue;
    const BodyKinematics& k = data.kin[i];
    const Vec3 wB = k.R_WB.transpose() * k.w_WB;
    T += 0.5 * b.mass * k.v_WBcm.squaredNorm() + 0.5 * wB.dot(b.I_Bcm_B * wB);
  }
  return T;
}

double PotentialEnergy(const Model& model, const Data& data) {
  double V = 0;
  for (size_t e = 0; e < model.elements.size(); ++e) V += data.element_energy[e].potential;
  return V;
}

void PostStep(const Model& model, Data& data) {
  if (model.num_element_discrete == 0) return;
  UpdateKinematics(model, data, data.t, data.x);
  for (const auto& e : model.elements)
    if (e->NumDiscreteStates() > 0) e->PostStep(model, data, data.Discrete(model, *e), data.events);
}

void NormalizeQuaternions(const Model& model, Eigen::VectorXd& x) {
  for (const Body& b : model.bodies) {
    if (b.kind != BodyKind::kFree) continue;
    auto q = StateOf(x, b).q_coeffs();
    q /= q.norm();
  }
}

}  // namespace mjm
