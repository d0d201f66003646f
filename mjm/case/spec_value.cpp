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
  using R = SpecValue::Rule;
  if (tok.size() == 2 && tok[0] == "settings") {  // ParseSettings: every number is positive
    Settings& t = spec.settings;
    const struct {
      const char* key;
      double* at;
      Dimension dim;
    } settings[] = {{"t_end", &t.t_end, dim::kTime},
                    {"dt", &t.dt, dim::kTime},
                    {"rtol", &t.rtol, dim::kNone},
                    {"atol", &t.atol, dim::kNone},
                    {"dt_min", &t.dt_min, dim::kTime},
                    {"dt_max", &t.dt_max, dim::kTime},
                    {"energy_tolerance", &t.energy_growth_tolerance, dim::kNone},
                    {"max_speed", &t.max_speed, dim::kVelocity},
                    {"max_angular_speed", &t.max_angular_speed, dim::kAngularVelocity}};
    for (const auto& k : settings)
      if (tok[1] == k.key) return {k.at, k.dim, R::kPositive};
    return {};
  }
  if (tok.size() == 2 && tok[0] == "output" && tok[1] == "dt")
    return {&spec.settings.output_dt, dim::kTime, R::kPositive};
  if (tok.size() < 3) return {};
  const std::vector<std::string> keys(tok.begin() + 2, tok.end());
  if (tok[0] == "tissues") {
    TissueSpec* t = Named(spec.tissues, tok[1]);
    const TissueType* type = t ? FindTissueType(t->type) : nullptr;
    return type && type->value ? type->value(*t, keys) : SpecValue{};
  }
  if (tok[0] == "bodies") {
    BodySpec* b = Named(spec.bodies, tok[1]);
    if (!b) return {};
    if (keys.size() == 1 && keys[0] == "mass" && b->mass) return {&*b->mass, dim::kMass};
    // an entry of a vector given as a list ("position.0"), read as the list's entries are
    const struct {
      const char* key;
      Vec3* v;
      Dimension dim;
    } vectors[] = {{"position", &b->position, dim::kLength},
                   {"com", &b->com, dim::kLength},
                   {"velocity", &b->velocity, dim::kVelocity},
                   {"angular_velocity", &b->angular_velocity, dim::kAngularVelocity}};
    if (keys.size() == 2 && keys[1].size() == 1 && keys[1][0] >= '0' && keys[1][0] <= '2')
      for (const auto& v : vectors)
        if (keys[0] == v.key) return {&(*v.v)[keys[1][0] - '0'], v.dim};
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
