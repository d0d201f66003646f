#include "mjm/case/spec_value.hpp"

#include <algorithm>
#include <cctype>

#include "mjm/case/case_spec.hpp"
#include "mjm/case/tissue_types.hpp"
#include "mjm/case/yaml_reader.hpp"

namespace mjm {

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> out(1);
  for (char c : path) {
    if (c == '.')
      out.emplace_back();
    else
      out.back() += c;
  }
  return out;
}

namespace {

// The element a path token names in a list: by index, or by its name (as studies::PathChild).
template <class T>
T* Named(std::vector<T>& list, const std::string& token) {
  if (!token.empty() && std::all_of(token.begin(), token.end(), ::isdigit)) {
    const size_t i = std::stoul(token);
    return i < list.size() ? &list[i] : nullptr;
  }
  for (T& e : list)
    if (e.name == token) return &e;
  return nullptr;
}

// A contact's law values, as the parser reads them for its kind (parser.cpp, ParseContact).
SpecValue ContactValue(contact::ContactLaw& L, const std::string& key) {
  using K = contact::ContactLaw::Kind;
  using R = SpecValue::Rule;
  const bool foundation = L.UsesThickness();
  if (key == "stiffness" && L.kind == K::kPenalty)
    return {&L.stiffness, Dimension{1, -2, -2}, R::kPositive};  // Pa/m
  if (key == "youngs_modulus" && foundation)
    return {&L.youngs_modulus, Dimension{1, -1, -2}, R::kPositive};
  // with per-surface layers the shared thickness may be zero
  if (key == "thickness" && foundation)
    return {&L.thickness, dim::kLength,
            L.layer_a.empty() && L.layer_b.empty() ? R::kPositive : R::kAny};
  if (key == "poisson" && foundation) return {&L.poisson, dim::kNone};
  if (key == "dissipation") return {&L.dissipation, Dimension{0, -1, 1}};
  if (key == "friction") return {&L.friction, dim::kNone};
  if (key == "slip_velocity") return {&L.slip_velocity, dim::kVelocity, R::kPositive};
  return {};
}

}  // namespace

SpecValue FindSpecValue(CaseSpec& spec, const std::string& path) {
  const std::vector<std::string> tok = SplitPath(path);
  if (tok.size() == 2 && tok[0] == "gravity" && tok[1].size() == 1 && tok[1][0] >= '0' &&
      tok[1][0] <= '2')
    return {&spec.gravity[tok[1][0] - '0'], dim::kAcceleration};
  if (tok.size() < 3) return {};
  const std::vector<std::string> keys(tok.begin() + 2, tok.end());
  if (tok[0] == "tissues") {
    TissueSpec* t = Named(spec.tissues, tok[1]);
    const TissueType* type = t ? FindTissueType(t->type) : nullptr;
    return type && type->value ? type->value(*t, keys) : SpecValue{};
  }
  if (tok[0] == "bodies") {
    BodySpec* b = Named(spec.bodies, tok[1]);
    if (b && keys.size() == 1 && keys[0] == "mass" && b->mass) return {&*b->mass, dim::kMass};
    return {};
  }
  if (tok[0] == "contacts") {
    ContactSpec* c = Named(spec.contacts, tok[1]);
    return c && keys.size() == 1 ? ContactValue(c->law, keys[0]) : SpecValue{};
  }
  return {};
}

void SetSpecValue(const SpecValue& v, const std::string& text, const std::string& file, Mark mark,
                  const std::string& path) {
  const YamlReader r(file, "");
  const double x = r.QuantityText(mark, text, v.dim, "", path);
  if (v.rule == SpecValue::Rule::kPositive && !(x > 0))
    throw InputError(file, mark, "", YamlReader::PositiveMessage(path, text));
  if (v.rule == SpecValue::Rule::kNonNegative && !(x >= 0))
    throw InputError(file, mark, "", "'" + path + "' must be >= 0");
  *v.value = x;
}

}  // namespace mjm
