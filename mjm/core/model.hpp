// Model (immutable after compilation) and Data (mutable scratch pad), after MuJoCo's
// mjModel/mjData. Pipeline functions take (const Model&, Data&); Data is sized once from the
// Model so that no step allocates.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "mjm/core/force_element.hpp"
#include "mjm/core/spatial.hpp"
#include "mjm/core/time_function.hpp"
#include "mjm/core/trimesh.hpp"
#include "mjm/core/worker_pool.hpp"

namespace mjm {

enum class BodyKind { kFree, kFixed, kPrescribed };

// One prescribed coordinate of a prescribed body: the function gives the position [m or rad],
// the velocity, or the acceleration of that coordinate.
enum class PrescribedKind { kPosition, kVelocity, kAcceleration };
struct PrescribedAxis {
  PrescribedKind kind = PrescribedKind::kPosition;
  TimeFunctionPtr f;  // null: coordinate held at its initial value
};

// Frame conventions: B is the body frame given in the case (origin Bo), Bcm the centre of
// mass with the axes of B. Internally a free body's state is that of Bcm.
struct Body {
  std::string name;
  BodyKind kind = BodyKind::kFree;
  double mass = 0;                      // [kg]
  Vec3 p_BoBcm_B = Vec3::Zero();        // centre of mass in B [m]
  Mat3 I_Bcm_B = Mat3::Identity();      // inertia about Bcm, B axes [kg m²]
  Mat3 I_Bcm_B_inv = Mat3::Identity();  // [1/(kg m²)]
  double I_min = 1;                     // smallest principal moment [kg m²]
  // Initial state of the body frame: origin position and orientation in world, origin velocity
  // and angular velocity in world.
  Vec3 p_WBo0 = Vec3::Zero();  // [m]
  Quat q_WB0 = Quat::Identity();
  Vec3 v_WBo0 = Vec3::Zero();  // [m/s]
  Vec3 w_WB0 = Vec3::Zero();   // [rad/s]
  // Prescribed bodies: x, y, z of Bo in world, then Cardan angles (x-y'-z'') of R_WB about
  // the initial orientation: R_WB(t) = R_WB0 · Rx(a) Ry(b) Rz(c).
  std::array<PrescribedAxis, 6> motion;
  int state_offset = -1;                // start of the 13 states of a free body, −1 otherwise
  std::shared_ptr<const TriMesh> mesh;  // optional surface, body frame [m]
};

// External load on a body: force at a point, or a pure torque; magnitude f(t) along a fixed
// direction expressed in world or in the body frame.
struct Load {
  enum class Kind { kForce, kTorque };
  std::string name;
  Kind kind = Kind::kForce;
  int body = -1;
  Vec3 p_BoP_B = Vec3::Zero();     // application point in B [m] (forces)
  Vec3 direction = Vec3::UnitX();  // unit vector
  bool direction_in_body = false;  // false: world frame
  TimeFunctionPtr magnitude;       // [N] or [N m]
};

enum class IntegratorKind { kSymplecticEuler, kRk4, kDormandPrince };
enum class StabilityPolicy { kRefuse, kWarn };

struct Settings {
  IntegratorKind integrator = IntegratorKind::kRk4;
  double t_end = 1.0;    // [s]
  double dt = 1e-4;      // fixed step; initial step for the adaptive integrator [s]
  bool adaptive = true;  // Dormand–Prince only: false runs it at the fixed step dt
  double rtol = 1e-6, atol = 1e-9;
  double dt_min = 1e-12, dt_max = 1e-2;  // adaptive step limits [s]
  StabilityPolicy stability = StabilityPolicy::kRefuse;
  double output_dt = 1e-3;  // output sampling interval [s]
  bool output_wrenches = false;
  // Divergence bounds: energy created beyond this fraction of the energy scale, speeds.
  double energy_growth_tolerance = 0.5;
  double max_speed = 1e3;          // [m/s]
  double max_angular_speed = 1e5;  // [rad/s]
};

struct Model {
  std::string name;
  Vec3 gravity = Vec3::Zero();  // [m/s²]
  std::vector<Body> bodies;
  std::vector<std::unique_ptr<ForceElement>> elements;
  std::vector<Load> loads;
  Settings settings;

  // Derived at Finalize(): state layout and output offsets.
  int num_free = 0;
  int num_body_states = 0;  // 13 per free body: p(3) q(4) v(3) ω_B(3)
  int num_element_states = 0;
  std::vector<int> element_state_offset;     // into the element part of the state
  std::vector<int> element_output_offset;    // into Data::element_out
  std::vector<int> element_discrete_offset;  // into Data::element_discrete
  int num_element_discrete = 0;
  int num_element_outputs = 0;
  // Three extra states integrated with the rest: work of loads and prescribed bodies on the
  // system [J], dissipated energy [J].
  int work_state = 0, dissipation_state = 0;
  int num_states = 0;
  // Consecutive elements of one kind, contact pairs or not (Evaluate times them apart).
  struct ElementRun {
    int begin = 0, end = 0;  // [begin, end) in elements
    bool contact = false;
  };
  std::vector<ElementRun> element_runs;

  // The static equilibrium the initial state was moved to (a case's `initial_equilibrium:`,
  // found when it was compiled); solved = false when the run starts from the pose as given.
  struct InitialEquilibrium {
    bool solved = false;
    int iterations = 0;
    double residual_force = 0, residual_torque = 0;  // largest over the free bodies [N], [N·m]
    double moved = 0, turned = 0;  // largest move of a free body from the given pose [m], [rad]
    // with `tone:`, the muscles' solved tone (name, activation) and the largest residual force
    // at the pose given without any tone and with it, before the bodies moved [N]
    std::vector<std::pair<std::string, double>> tone;
    double tone_force_before = 0, tone_force_after = 0;
    // with `tone: {pose: solved}`: the tone solved with the pose — its Gauss–Newton iterations
    // and the largest move of a free body it made before the exact equilibrium [m], [rad]
    bool tone_pose_solved = false;
    int tone_iterations = 0;
    double tone_moved = 0, tone_turned = 0;
  };
  InitialEquilibrium initial_equilibrium;

  // The bone surfaces reconstructed for this compile (geometry.points or digitise; a study's
  // later variants share the first one's): how many were made and in what wall time [s], how
  // many were read back from the surface store, and the store's folder ("" if none).
  struct Reconstructions {
    int made = 0, read = 0;
    double made_s = 0;
    std::string store;
  };
  Reconstructions reconstructions;

  int FindBody(const std::string& body_name) const;
  // Computes the derived layout; call once after filling bodies and elements.
  void Finalize();
};

enum WrenchCategory { kTissue = 0, kDamping = 1, kContact = 2, kLoadCat = 3, kNumCategories = 4 };

// Per-body kinematics in world, all bodies (free, fixed, prescribed).
struct BodyKinematics {
  Mat3 R_WB = Mat3::Identity();
  Vec3 p_WBcm = Vec3::Zero();    // [m]
  Vec3 v_WBcm = Vec3::Zero();    // [m/s]
  Vec3 w_WB = Vec3::Zero();      // [rad/s]
  Vec3 a_WBcm = Vec3::Zero();    // [m/s²] (prescribed: from the motion; free: after dynamics)
  Vec3 alpha_WB = Vec3::Zero();  // [rad/s²]
  Quat q_WB = Quat::Identity();

  // Point P given as an offset from the centre of mass in body axes.
  Vec3 PointW(const Vec3& p_BcmP_B) const { return p_WBcm + R_WB * p_BcmP_B; }
  Vec3 PointVelocityW(const Vec3& p_BcmP_B) const { return v_WBcm + w_WB.cross(R_WB * p_BcmP_B); }
};

struct BodyWrench {
  std::array<Vec3, kNumCategories> f_W;  // force [N]
  std::array<Vec3, kNumCategories> t_W;  // torque about Bcm [N m]
  void Clear() {
    for (auto& f : f_W) f.setZero();
    for (auto& t : t_W) t.setZero();
  }
};

// Where the time goes (issue 9), for summary.json. Evaluations that cost more than ~20 µs are
// all timed (a clock read is ~25 ns); of cheaper ones every `every`-th, and the sums are scaled
// to all evaluations, so profiling a small model costs a few clock reads per `every` steps.
struct StageProfile {
  int every = 0;          // 0: off
  int countdown = 0;      // evaluations until the next timed one
  int period = 1;         // evaluations the next timed one stands for (its weight)
  long evaluations = 0;   // all of them
  long timed = 0;         // evaluations timed
  bool timing = false;    // the evaluation in progress is timed (elements may add their split)
  double clock_cost = 0;  // one clock read, subtracted from every interval [s]
  // Seconds, each timed evaluation weighted by the evaluations it stands for.
  double evaluate = 0;           // whole evaluations
  double tissues = 0;            // non-contact force elements
  double contact = 0;            // contact pairs, detection included
  double contact_detection = 0;  // broad + narrow phase and penetration search of the pairs
  // the evaluation in progress, unweighted (its weight is known only at its end)
  double pending_tissues = 0, pending_contact = 0, pending_detection = 0;
  // Contact pair evaluations, every one counted (timed or not), and those that ran a full
  // detection (the others reused the temporal coherence's lists).
  long contact_evaluations = 0, full_detections = 0;
  // Rejected adaptive steps, each counted at the state with the largest scaled error (what
  // limits the step there); sized at the start of a profiled run, empty otherwise.
  std::vector<long> rejected_by_state;
};

// The elements' working memory (ForceElement::MakeScratch), one slot per element, null where
// an element needs none. A copy of Data gets its own copies (a copy is evaluated apart).
class ElementScratchSlots {
 public:
  ElementScratchSlots() = default;
  explicit ElementScratchSlots(const Model& model);
  ElementScratchSlots(const ElementScratchSlots& o) { *this = o; }
  ElementScratchSlots& operator=(const ElementScratchSlots& o);
  ElementScratchSlots(ElementScratchSlots&&) = default;
  ElementScratchSlots& operator=(ElementScratchSlots&&) = default;
  ElementScratch* operator[](int element) const { return slots_[element].get(); }
  void Invalidate() {  // every element's (ElementScratch::Invalidate)
    for (auto& s : slots_)
      if (s) s->Invalidate();
  }

 private:
  std::vector<std::unique_ptr<ElementScratch>> slots_;
};

struct Data {
  explicit Data(const Model& model);

  double t = 0;          // time of the state x [s]
  double t_eval = 0;     // time of the evaluation in progress (stages differ from t) [s]
  Eigen::VectorXd x;     // full state (bodies, element states, work, dissipation)
  Eigen::VectorXd xdot;  // derivative at (t, x) after Evaluate
  std::vector<BodyKinematics> kin;
  std::vector<BodyWrench> wrench;
  std::vector<double> element_out;
  std::vector<ElementEnergy> element_energy;
  std::vector<double> element_discrete;  // discrete element states (latches)
  std::vector<ElementEvent> events;      // reported by elements during the run
  // Extra wrench per body at its centre of mass (world), set by analyses such as laxity tests;
  // zero in ordinary runs. Counted as load.
  std::vector<Vec3> applied_f_W, applied_t_W;
  double power_in = 0;  // power of loads and prescribed bodies into the system [W]
  StageProfile profile;
  ElementScratchSlots element_scratch;
  // Threads for the elements' Prepare, set by the run loop for its own Data (RunControl::threads)
  WorkerPoolRef workers;
  // Integrator scratch, sized once.
  std::vector<Eigen::VectorXd> stage;
  Eigen::VectorXd xtmp, xerr;

  // Adds force f_W [N] applied at world point p_W [m] to body b.
  void AddForce(int b, WrenchCategory c, const Vec3& f_W, const Vec3& p_W) {
    wrench[b].f_W[c] += f_W;
    wrench[b].t_W[c] += (p_W - kin[b].p_WBcm).cross(f_W);
  }
  void AddTorque(int b, WrenchCategory c, const Vec3& t_W) { wrench[b].t_W[c] += t_W; }
  // The discrete states of element e.
  double* Discrete(const Model& model, const ForceElement& e);
  const double* Discrete(const Model& model, const ForceElement& e) const;
  // Element e's working memory, of the type its MakeScratch made.
  template <class T>
  T& Scratch(const ForceElement& e) const {
    return static_cast<T&>(*element_scratch[e.index()]);
  }
};

// Origin kinematics of the body frame from the centre-of-mass kinematics.
Vec3 OriginPosition(const Body& body, const BodyKinematics& k);
Vec3 OriginVelocity(const Body& body, const BodyKinematics& k);
Vec3 OriginAcceleration(const Body& body, const BodyKinematics& k);

}  // namespace mjm
