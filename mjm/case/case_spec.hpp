// Plain description of a case as read from its YAML file, SI units, every element with the
// file position it came from. Compile() turns it into a Model and checks the physics.
#pragma once

#include <any>
#include <array>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "contact/mesh_contact.hpp"
#include "geometry/digitise.hpp"
#include "mjm/analysis/equilibrium.hpp"
#include "mjm/core/input_error.hpp"
#include "mjm/core/model.hpp"
#include "mjm/forearm/surrogate.hpp"
#include "tissues/force_law.hpp"
#include "tissues/joint_friction.hpp"
#include "tissues/joint_limit.hpp"
#include "tissues/ligament.hpp"
#include "tissues/muscle.hpp"

namespace mjm {

// A time function as read (SI), built by the compiler (BuildTimeFunction).
struct TimeFunctionSpec {
  enum class Kind { kNone, kConstant, kRamp, kSmoothStep, kSine, kHalfSine, kTable };
  Kind kind = Kind::kNone;                      // none: not given
  double value = 0;                             // constant
  double start = 0, end = 0, from = 0, to = 0;  // ramp, smooth step [s], [s]; half-sine start
  double amplitude = 0, frequency = 0, phase = 0, offset = 0;  // sine [Hz], [rad]; half-sine
  double duration = 0;                                         // half-sine [s]
  std::vector<double> t, y;                                    // table [s], values
  Interpolation interpolation = Interpolation::kLinear;
  std::string label;         // the table's name in messages
  Mark mark;                 // where it was read, for the error of an invalid function
  std::string element, key;  // "loads[0] 'push'", "magnitude"
  bool given() const { return kind != Kind::kNone; }
};

// The runtime function of a spec (null when not given); throws InputError at its place in file.
TimeFunctionPtr BuildTimeFunction(const TimeFunctionSpec& f, const std::string& file);

struct MotionSpec {
  PrescribedKind kind = PrescribedKind::kPosition;
  TimeFunctionSpec f;
};

struct GeometrySpec {
  std::string file;               // as written in the case
  std::string path;               // resolved against the case file's folder
  bool points = false;            // a point cloud to reconstruct (else a mesh)
  double unit = 1.0;              // [m per file unit]
  std::optional<double> density;  // [kg/m³]: mass properties from the geometry
  // [kg]: the geometry as a uniform solid of this mass (a bone of a cited mass): its centre of
  // mass and inertia from the surface, the density mass / volume; not with density
  std::optional<double> mass;
  double edge = 0;  // one remeshing edge for point clouds [m]; 0: from the cloud's curvature
  // Boxes in the body frame B [m] where a reconstructed surface keeps the finest edge whatever
  // its curvature (the articular surfaces): {lo_B, hi_B}
  std::vector<std::pair<Vec3, Vec3>> fine;
  // A mesh digitised (simulated arm, geometry/digitise.hpp) and reconstructed from the cloud
  // when the case is compiled: the whole chain of seed 002, from a source surface.
  std::optional<geometry::DigitiseOptions> digitise;
  // placement of the file's coordinates M in the body frame B: p_B = R_BM (scale ⊙ p_M) + p_BM
  Vec3 scale = Vec3::Ones();            // per file axis, > 0 (seed 001 Appendix A scaling)
  Vec3 position = Vec3::Zero();         // p_BM [m]
  Quat orientation = Quat::Identity();  // R_BM
  // A surface to show only (VTK output; an imported model's merged bones): not checked for
  // self-intersection or size, and no contact pair may use it
  bool display = false;
  Mark mark;
};

struct BodySpec {
  std::string name, path;  // path: "bodies[2] 'head'"
  Mark mark;
  BodyKind kind = BodyKind::kFree;
  std::optional<double> mass;  // [kg]
  Mark mass_mark;
  Vec3 com = Vec3::Zero();      // [m], body frame
  std::optional<Mat3> inertia;  // [kg m²] about the COM, body axes
  Mark inertia_mark;
  Vec3 position = Vec3::Zero();  // [m]
  Quat orientation = Quat::Identity();
  Vec3 velocity = Vec3::Zero();          // [m/s]
  Vec3 angular_velocity = Vec3::Zero();  // [rad/s], world
  std::array<MotionSpec, 6> motion;      // x y z rx ry rz
  bool has_motion = false;
  Mark motion_mark;
  std::optional<GeometrySpec> geometry;
};

struct BodyRef {
  std::string name;
  Mark mark;
};

struct FrameSpec {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

struct PathPointSpec {
  BodyRef body;
  Vec3 point = Vec3::Zero();  // [m], body frame
};

struct WrapSpec {
  BodyRef body;
  Mark mark;
  WrapObstacle::Kind kind = WrapObstacle::Kind::kSphere;
  Vec3 center = Vec3::Zero();           // [m], body frame
  Vec3 axis = Vec3::UnitZ();            // cylinder axis, body frame
  double radius = 0;                    // [m]
  Vec3 radii = Vec3::Zero();            // ellipsoid semi-axes [m]
  Quat orientation = Quat::Identity();  // ellipsoid axes in the body frame
  int segment = 0;
};

// A force law as read (SI): its kind and numbers, built into the runtime law by the compiler
// (TissueBuild::Law), so that a study changes a law's parameters in the spec.
struct ForceLawSpec {
  enum class Kind { kNone, kLinearTension, kPolynomial, kTable, kBlankevoort, kMattucci };
  Kind kind = Kind::kNone;           // none: no law (a free bushing axis)
  std::vector<double> coefficients;  // polynomial f = Σ cᵢ xⁱ [N per xⁱ]
  double stiffness = 0;              // linear tension [N per x]; Blankevoort [N]
  double transition_strain = 0.03;   // Blankevoort ε_l
  std::vector<double> x, f;          // table points: x [m, rad or 1], f [N or N·m]
  // a table's extrapolation slopes [f per x] before its first and after its last point; NaN:
  // its end slopes
  double slope_below = std::numeric_limits<double>::quiet_NaN();
  double slope_above = std::numeric_limits<double>::quiet_NaN();
  std::string label;        // the table's name in messages
  MattucciParams mattucci;  // Mattucci & Cronin (2015) curve
  Mark mark;                // where it was read, for the error of an invalid law
  std::string key;          // its key in the element ("law", "axes.ry")
};

struct LawSpec {
  ForceLawSpec law;
  LawVariable variable = LawVariable::kDeflection;
  std::optional<double> fail_deflection;  // [m] Mattucci's d_fail
  // failure: false: past d_fail the force holds (the event is still reported)
  PastFailure past_failure = PastFailure::kReleases;
};

// One tissue element: what every type has, and its type's own spec (tissue_types.hpp: a
// LigamentSpec for `type: ligament`, …). std::any is an open variant: a new type needs no edit
// here, and Params<T>() is a typed access that throws std::bad_any_cast on the wrong type.
struct TissueSpec {
  std::string name, type, path_text;  // path_text: "tissues[3] 'ALL_C4C5'"
  Mark mark;
  BodyRef body1, body2;    // the ends (a path's first and last point)
  bool may_close = false;  // a path of three or more points may start and end on one body
  std::any params;

  template <class T>
  const T& Params() const {
    return std::any_cast<const T&>(params);
  }
  template <class T>
  T& Params() {
    return std::any_cast<T&>(params);
  }
};

struct LoadSpec {
  std::string name, type, path;
  Mark mark;
  BodyRef body;
  Vec3 point = Vec3::Zero();  // [m], body frame
  Vec3 direction = Vec3::UnitX();
  Mark direction_mark;
  bool direction_in_body = false;
  TimeFunctionSpec magnitude;  // [N] or [N m]
};

struct ContactSpec {
  std::string name, path;
  Mark mark;
  BodyRef body1, body2;
  contact::ContactLaw law;
};

// A named pose: body frames placed for calibration (bodies not listed keep their initial pose).
struct PoseSpec {
  std::string name;
  Mark mark;
  std::vector<std::pair<BodyRef, FrameSpec>> bodies;
};

// A closed-form surrogate analysis instead of a multibody model (no settings or bodies):
// seed 000's forearm PR-H-R-S mechanism swept from supination to pronation.
struct SurrogateSpec {
  bool present = false;
  Mark mark;
  forearm::Geometry geometry;
  forearm::Springs springs;
  double l0 = 0, gap0 = 0;  // gap model s̄ = −s + l₀ sin ϑ + s̄₀ [m]
  double phi_from = -kPi / 2, phi_to = kPi / 2, phi_step = kPi / 36;  // sweep of φ* [rad]
  double theta_max_ref = 0, gap_max_ref = 0;  // reference maxima to mark (Table 1) [rad], [m]
  // optional measured sway and gap vs pronation: identification of c_ϑ/c_s (eq. 25)
  forearm::Measured measured;
  std::string measured_file;
  double sigma_theta = 0.5 * kPi / 180, sigma_gap = 0.05e-3;  // [rad], [m]
  bool fit_gap0 = false;
};

// A quasi-static analysis instead of a time integration (`static:`): an equilibrium of the free
// bodies at each t_k = k t_end / steps (k = 0 … steps), drivers, prescribed motions and loads
// evaluated at t_k, each solved by Newton's method (mjm/analysis/equilibrium.hpp) from the last.
// A finite helical axis reported along a static sweep (helical_axes.csv): body's displacement
// relative to relative_to (world when empty) from the first equilibrium (cumulative) and from the
// previous one (per step), against an optional reference line from → to in relative_to's frame.
struct HelicalAxisSpec {
  std::string name, path;
  Mark mark;
  BodyRef body, relative_to;
  bool has_reference = false;
  Vec3 from = Vec3::Zero(), to = Vec3::Zero();  // [m]
};

// The equilibrium solver's keys, as `static:` and `initial_equilibrium:` give them.
struct EquilibriumTolerances {
  double force_tol = 1e-6;   // [N]
  double torque_tol = 1e-8;  // [N·m]
  int max_iterations = 100;
  // also converged when the Newton step is below both (0: off), see EquilibriumOptions
  double translation_tol = 0;                      // [m]
  double rotation_tol = 0;                         // [rad]
  EquilibriumOptions Options(double time) const {  // at `time` [s]
    EquilibriumOptions o;
    o.time = time;
    o.force_tol = force_tol;
    o.torque_tol = torque_tol;
    o.max_iterations = max_iterations;
    o.step_translation_tol = translation_tol;
    o.step_rotation_tol = rotation_tol;
    return o;
  }
};

struct StaticSpec : EquilibriumTolerances {
  bool present = false;
  Mark mark;
  int steps = 10;
  // the swept variable for plots and summary.json: x_k = from + (to − from) k / steps
  std::string abscissa_label = "t [s]";
  double abscissa_from = 0, abscissa_to = 0;
  bool has_abscissa = false;
  std::vector<HelicalAxisSpec> helical_axes;
};

// `initial_equilibrium:` a run (or every run of a study) starts from the static equilibrium of
// its free bodies at t = 0 under gravity, loads and prescribed motions, found from the pose given
// by Newton's method (mjm/analysis/equilibrium.hpp), velocities zero.
struct InitialEquilibriumSpec : EquilibriumTolerances {
  bool present = false;
  Mark mark;
  // `tone: {muscles: all | [names], minimum}`: those muscles' constant activations solved
  // first, at the pose given, to balance the loads there with the least activation
  // (BalanceWithStates), each at least `minimum`; then the bodies' equilibrium with that tone
  bool tone = false;
  bool tone_all = false;
  std::vector<std::string> tone_muscles;
  double tone_minimum = 0;  // [-]
  // `pose: solved`: the tone solved together with the pose (BalanceWithStatesAndPose), for a
  // load the tissues must deform to carry; `given` (default): at the pose given
  bool tone_with_pose = false;
  Mark tone_mark;
};

struct CaseSpec {
  std::string file;  // as given by the user
  std::string name, description;
  Vec3 gravity = Vec3::Zero();
  Settings settings;
  Mark settings_mark;
  Mark output_dt_mark;  // line 0: output.dt not given
  std::vector<BodySpec> bodies;
  std::vector<TissueSpec> tissues;
  std::vector<LoadSpec> loads;
  std::vector<PoseSpec> poses;
  std::vector<ContactSpec> contacts;
  SurrogateSpec surrogate;
  bool cyclic = false;  // the case has a `cyclic:` protocol (mjm run tunes and runs it)
  StaticSpec statics;   // `static:`: mjm run solves equilibria instead of integrating
  InitialEquilibriumSpec initial_equilibrium;
};

// Reads a case file. Throws InputError with file:line:col on any problem.
CaseSpec ParseCaseFile(const std::string& path);
CaseSpec ParseCaseString(const std::string& yaml_text, const std::string& file_label,
                         const std::string& base_dir);

class SurfaceCache;
// Builds the model; throws InputError naming the element for physically invalid input. With a
// cache, meshes and contact surfaces come from it (made there the first time): the variants
// of a study share them (surface_cache.hpp).
Model Compile(const CaseSpec& spec, SurfaceCache* surfaces = nullptr);

struct StabilityEstimate;
// Refuses (throws InputError) or warns (appends to warnings) about a fixed step above the
// critical one of the model's integrator; returns the estimate.
StabilityEstimate CheckStability(const CaseSpec& spec, const Model& model,
                                 std::vector<std::string>& warnings);

}  // namespace mjm
