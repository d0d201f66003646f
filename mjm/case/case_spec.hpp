// Plain description of a case as read from its YAML file, SI units, every element with the
// file position it came from. Compile() turns it into a Model and checks the physics.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "mjm/core/input_error.hpp"
#include "mjm/core/model.hpp"

namespace mjm {

struct MotionSpec {
  PrescribedKind kind = PrescribedKind::kPosition;
  TimeFunctionPtr f;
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
};

struct BodyRef {
  std::string name;
  Mark mark;
};

struct FrameSpec {
  Vec3 position = Vec3::Zero();
  Quat orientation = Quat::Identity();
};

struct TissueSpec {
  std::string name, type, path;
  Mark mark;
  BodyRef body1, body2;
  // spring_dashpot
  Vec3 point1 = Vec3::Zero(), point2 = Vec3::Zero();  // [m], body frames
  double stiffness = 0, damping = 0;                  // [N/m], [N·s/m]
  std::optional<double> rest_length;                  // [m]
  // bushing
  FrameSpec frame1;
  std::optional<FrameSpec> frame2;
  Mat6 stiffness6 = Mat6::Zero(), damping6 = Mat6::Zero();
};

struct LoadSpec {
  std::string name, type, path;
  Mark mark;
  BodyRef body;
  Vec3 point = Vec3::Zero();  // [m], body frame
  Vec3 direction = Vec3::UnitX();
  Mark direction_mark;
  bool direction_in_body = false;
  TimeFunctionPtr magnitude;  // [N] or [N m]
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
};

// Reads a case file. Throws InputError with file:line:col on any problem.
CaseSpec ParseCaseFile(const std::string& path);
CaseSpec ParseCaseString(const std::string& yaml_text, const std::string& file_label,
                         const std::string& base_dir);

// Builds the model; throws InputError naming the element for physically invalid input.
Model Compile(const CaseSpec& spec);

}  // namespace mjm
