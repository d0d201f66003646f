// The tissue element types of a case file (`tissues[]`), one entry each in one table: the keys
// the type takes (the strict reader's allowed keys, and the field tables of the case-format
// pages docs/case-format/tissues/<type>.md, which a test checks against them), the plain-data
// spec the keys are read into, and the build that turns the spec into a ForceElement. Adding a
// type is one entry in tissue_types.cpp besides its force element (docs/contributing.md).
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/spec_value.hpp"
#include "tissues/penalty_joint.hpp"

namespace YAML {
class Node;
}

namespace mjm {

class YamlReader;

// ---- The types' specs (SI units; points and frames in the body frames) ----

// body1/point1 … body2/point2 of a two-point element; the bodies are TissueSpec::body1/body2.
struct SpringDashpotSpec {
  Vec3 point1 = Vec3::Zero(), point2 = Vec3::Zero();  // [m]
  double stiffness = 0;                               // [N/m]
  double damping = 0;                                 // [N·s/m]
  std::optional<double> rest_length;                  // [m]; none: the initial distance
};

struct PenaltyJointSpec {
  PenaltyJoint::Kind kind = PenaltyJoint::Kind::kSpherical;
  Vec3 point1 = Vec3::Zero(), point2 = Vec3::Zero();  // [m]
  Vec3 axis1 = Vec3::UnitZ(), axis2 = Vec3::UnitZ();  // revolute / universal axes
  double stiffness = 0, damping = 0;                  // [N/m], [N·s/m]
  double rotational_stiffness = 0;                    // [N·m/rad]
  double rotational_damping = 0;                      // [N·m·s/rad]
};

// frame1 in body1, frame2 in body2 (none: coincident with frame1 at the initial pose).
struct BushingFramesSpec {
  FrameSpec frame1;
  std::optional<FrameSpec> frame2;
};

struct LinearBushingSpec {
  BushingFramesSpec frames;
  Mat6 stiffness = Mat6::Zero();  // blocks [N/m], [N/rad], [N·m/rad]
  Mat6 damping = Mat6::Zero();    // the same with ·s
};

struct NonlinearBushingSpec {
  BushingFramesSpec frames;
  std::array<ForceLawSpec, 6> axis_laws;  // x y z [N of m], rx ry rz [N·m of rad]; none: free
  Mat6 coupling = Mat6::Zero();           // linear stiffness added to the axis laws
  Mat6 damping = Mat6::Zero();
  // relaxation: a Maxwell branch per axis (tissues/nonlinear_bushing.hpp); zero: none
  Vec6 relaxation_stiffness = Vec6::Zero();  // k_m [N/m ×3, N·m/rad ×3]
  double relaxation_time = 0;                // τ [s]
};

struct JointLimitSpec {
  BushingFramesSpec frames;
  Vec3 axis = Vec3::UnitZ();  // in frame1
  JointLimitParams limit;
};

struct JointFrictionSpec {
  BushingFramesSpec frames;
  Vec3 axis = Vec3::UnitZ();  // in frame1
  JointFrictionParams friction;
};

// origin, via points, insertion; obstacles wrapped by its segments
struct TissuePathSpec {
  std::vector<PathPointSpec> points;
  std::vector<WrapSpec> wraps;
};

struct LigamentSpec {
  TissuePathSpec path;
  LawSpec law;
  // the slack length L₀: given, or calibrated at the reference pose (none: taut and unloaded)
  std::optional<double> slack_length;      // [m]
  std::optional<double> reference_strain;  // L₀ = L_ref / (1 + ε_ref)
  std::optional<double> reference_force;   // [N]: f(L_ref) = F_ref
  std::string reference_pose;              // name in CaseSpec::poses; empty: the initial pose
  Mark reference_pose_mark;
  double damping = 0;  // [N·s/m]
};

struct MuscleSpec {
  TissuePathSpec path;
  MuscleParams muscle;
  TimeFunctionSpec excitation;  // u(t) in [0, 1]; not given: the muscle's default (0)
  BodyRef vestibular_body;      // reflex.vestibular.body (empty: none)
};

// ---- The table ----

// One key of a type: `value` says what it takes (with its unit), `meaning` what it does,
// including its default or "required".
struct TissueField {
  std::string key, value, meaning;
};

// What a type's build sees: the case, the bodies compiled so far, the element being built and
// the indices of its end bodies.
struct TissueBuild {
  const CaseSpec& spec;
  const Model& model;
  const TissueSpec& tissue;
  int body1 = 0, body2 = 0;
  // the index of the body `ref` names, or an InputError naming `key` ("path[1].body")
  int Body(const BodyRef& ref, const std::string& key) const;
  // the runtime law of a law spec, or an InputError at the law's place
  ForceLawPtr Law(const ForceLawSpec& law) const;
};

struct TissueType {
  std::string name;                 // `type:` in the case file
  std::string summary;              // its force law, one line
  std::vector<TissueField> fields;  // every key besides name and type, in the reader's order
  // Reads the keys of n (already checked against `fields`) into t.params and sets t.body1,
  // t.body2 (and t.may_close). Throws InputError.
  void (*parse)(const YamlReader& r, const YAML::Node& n, TissueSpec& t);
  // Throws std::invalid_argument (the compiler adds the element's place) or InputError.
  std::unique_ptr<ForceElement> (*build)(const TissueBuild& b);
  // The spec's number at keys below the element ("damping", "stiffness.4", "law.stiffness"),
  // with the dimension and sign rule `parse` reads it with, for a study to set (spec_value.hpp);
  // empty when the keys name no number the spec holds as given. Null: the type has none.
  SpecValue (*value)(TissueSpec& t, const std::vector<std::string>& keys) = nullptr;

  std::vector<std::string> Keys() const;  // name, type, then the fields' keys
};

// Every tissue type, in the order `type:` lists them in messages.
const std::vector<TissueType>& TissueTypes();
// The type named `name`, or null.
const TissueType* FindTissueType(const std::string& name);

// The index of the body ref names in m; throws InputError naming key ("body1") and the bodies.
int LookupBody(const CaseSpec& spec, const Model& m, const BodyRef& ref, const std::string& path,
               const std::string& key);

}  // namespace mjm
