#include "mjm/core/model.hpp"

#include <iterator>
#include <stdexcept>

#include "mjm/core/body_state.hpp"

namespace mjm {

const char* ElementKindName(ElementKind kind) {
  // in the order of ElementKind
  static constexpr const char* kNames[] = {
      "spring_dashpot", "ligament",       "bushing", "nonlinear_bushing", "joint",
      "joint_limit",    "joint_friction", "muscle",  "contact",           "other"};
  static_assert(std::size(kNames) == static_cast<size_t>(ElementKind::kOther) + 1);
  return kNames[static_cast<size_t>(kind)];
}

int Model::FindBody(const std::string& body_name) const {
  for (size_t i = 0; i < bodies.size(); ++i)
    if (bodies[i].name == body_name) return static_cast<int>(i);
  return -1;
}

void Model::Finalize() {
  num_free = 0;
  for (auto& b : bodies) {
    if (b.kind == BodyKind::kFree) {
      b.state_offset = FreeBodyState<Eigen::VectorXd>::kSize * num_free;
      ++num_free;
    } else {
      b.state_offset = -1;
    }
  }
  num_body_states = FreeBodyState<Eigen::VectorXd>::kSize * num_free;
  num_element_states = 0;
  num_element_outputs = 0;
  num_element_discrete = 0;
  element_state_offset.clear();
  element_output_offset.clear();
  element_discrete_offset.clear();
  element_runs.clear();
  for (size_t i = 0; i < elements.size(); ++i) {
    auto& e = elements[i];
    const bool contact = e->kind() == ElementKind::kContact;
    if (element_runs.empty() || element_runs.back().contact != contact)
      element_runs.push_back({static_cast<int>(i), static_cast<int>(i), contact});
    ++element_runs.back().end;
    e->set_index(static_cast<int>(i));
    element_state_offset.push_back(num_element_states);
    element_output_offset.push_back(num_element_outputs);
    element_discrete_offset.push_back(num_element_discrete);
    num_element_states += e->NumStates();
    num_element_outputs += static_cast<int>(e->OutputNames().size());
    num_element_discrete += e->NumDiscreteStates();
  }
  work_state = num_body_states + num_element_states;
  dissipation_state = work_state + 1;
  num_states = dissipation_state + 1;
}

Data::Data(const Model& model)
    : x(Eigen::VectorXd::Zero(model.num_states)),
      xdot(Eigen::VectorXd::Zero(model.num_states)),
      kin(model.bodies.size()),
      wrench(model.bodies.size()),
      element_out(model.num_element_outputs, 0.0),
      element_energy(model.elements.size()),
      element_discrete(model.num_element_discrete, 0.0),
      applied_f_W(model.bodies.size(), Vec3::Zero()),
      applied_t_W(model.bodies.size(), Vec3::Zero()),
      element_scratch(model),
      stage(7, Eigen::VectorXd::Zero(model.num_states)),
      xtmp(Eigen::VectorXd::Zero(model.num_states)),
      xerr(Eigen::VectorXd::Zero(model.num_states)) {
  if (model.num_states == 0 && !model.bodies.empty())
    throw std::logic_error("Data built from a model that was not finalised");
}

ElementScratchSlots::ElementScratchSlots(const Model& model) {
  slots_.reserve(model.elements.size());
  for (const auto& e : model.elements) slots_.push_back(e->MakeScratch(model));
}

ElementScratchSlots& ElementScratchSlots::operator=(const ElementScratchSlots& o) {
  if (this == &o) return *this;
  slots_.clear();
  slots_.reserve(o.slots_.size());
  for (const auto& s : o.slots_) slots_.push_back(s ? s->Clone() : nullptr);
  return *this;
}

double* Data::Discrete(const Model& model, const ForceElement& e) {
  return element_discrete.data() + model.element_discrete_offset[e.index()];
}
const double* Data::Discrete(const Model& model, const ForceElement& e) const {
  return element_discrete.data() + model.element_discrete_offset[e.index()];
}

Vec3 OriginPosition(const Body& body, const BodyKinematics& k) {
  return k.p_WBcm - k.R_WB * body.p_BoBcm_B;
}
Vec3 OriginVelocity(const Body& body, const BodyKinematics& k) {
  return k.v_WBcm - k.w_WB.cross(k.R_WB * body.p_BoBcm_B);
}
Vec3 OriginAcceleration(const Body& body, const BodyKinematics& k) {
  const Vec3 r = k.R_WB * body.p_BoBcm_B;
  return k.a_WBcm - k.alpha_WB.cross(r) - k.w_WB.cross(k.w_WB.cross(r));
}

}  // namespace mjm
