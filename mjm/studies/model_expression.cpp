#include "mjm/studies/model_expression.hpp"

#include <utility>

#include "mjm/analysis/compare.hpp"

namespace mjm {

std::vector<std::string> ModelExpression::Columns() const {
  std::vector<std::string> out;
  for (const std::string* body : {&column, &minus}) {
    if (body->empty()) continue;
    if (twist) {
      out.push_back(*body + ".qw");
      out.push_back(*body + ".q" + std::string(1, twist));
    } else {
      out.push_back(*body);
    }
  }
  for (const std::string& p : plus) out.push_back(p);
  return out;
}

std::vector<double> ModelExpression::Evaluate(
    const std::vector<const std::vector<double>*>& columns, double unit) const {
  size_t k = 0;
  auto next = [&]() -> const std::vector<double>& { return *columns.at(k++); };
  std::vector<double> y, less;
  if (twist) {
    const std::vector<double>& qw = next();
    y = UnwrappedTwist(qw, next());
    if (!minus.empty()) {
      const std::vector<double>& mw = next();
      less = UnwrappedTwist(mw, next());
    }
  } else {
    y = next();
    if (!minus.empty()) less = next();
    for (size_t p = 0; p < plus.size(); ++p) {
      const std::vector<double>& add = next();
      for (size_t i = 0; i < y.size() && i < add.size(); ++i) y[i] += add[i];
    }
  }
  return ScaledDifference(std::move(y), less, scale, zero_start, unit);
}

ModelExpression ReadModelExpression(const SpecReader& r, const YAML::Node& m,
                                    const std::vector<std::string>& extra) {
  ModelExpression e;
  e.place = r.Place(m);
  if (m.IsScalar()) {
    e.column = m.as<std::string>();
    return e;
  }
  if (!m.IsMap())
    r.Fail(m, "'model' is a column name or {column, plus, minus, twist, scale, zero_start}");
  std::vector<std::string> keys = {"column", "plus", "minus", "twist", "scale", "zero_start"};
  keys.insert(keys.end(), extra.begin(), extra.end());
  r.CheckKeys(m, "", keys);
  e.column = r.Str(m, "column");
  if (m["minus"]) e.minus = r.Str(m, "minus");
  if (const YAML::Node a = m["twist"]) {
    const std::string axis = a.IsScalar() ? a.as<std::string>() : "";
    if (axis != "x" && axis != "y" && axis != "z")
      r.Fail(a, "'twist' is x, y or z (the world axis; 'column' and 'minus' name bodies)");
    e.twist = axis[0];
  }
  if (const YAML::Node p = m["plus"]) {
    if (!p.IsSequence() || p.size() == 0)
      r.Fail(p, "'plus' is a list of model columns added to 'column'");
    if (e.twist) r.Fail(p, "'plus' adds columns; it does not go with 'twist'");
    for (const YAML::Node& q : p) {
      if (!q.IsScalar()) r.Fail(q, "'plus' is a list of model columns added to 'column'");
      e.plus.push_back(q.as<std::string>());
    }
  }
  if (m["zero_start"]) e.zero_start = r.Bool(m["zero_start"], "", "zero_start");
  if (m["scale"]) e.scale = r.Quantity(m["scale"], "scale", dim::kNone);
  return e;
}

}  // namespace mjm
