// Tension-only ligament along a TissuePath (straight, via points, wrapping), Kelvin–Voigt:
//   x = (L − L0)/L0 (strain laws) or L − L0 (deflection laws),
//   T = max(0, f(x) + c L̇) while stretched (x > 0), T = 0 when slack — a slack ligament never
//   pushes and its damper is idle; V = L0 ∫f dε or ∫f dδ; dissipated power (T − f) L̇ ≥ 0.
// Optional failure at a deflection d_fail: once the deflection exceeds it the ligament either
// carries no load for the rest of the run (PastFailure::kReleases) or keeps its law's force
// (kHolds: a law that holds its maximum past the measured curve, Mattucci with failure: false);
// either way the first crossing is reported as an event with its time, so that a run whose
// ligaments pass their measured failure is never read as uninjured tissue.
#pragma once

#include <optional>

#include "tissues/force_law.hpp"
#include "tissues/path.hpp"

namespace mjm {

enum class LawVariable { kStrain, kDeflection };
enum class PastFailure { kReleases, kHolds };

class Ligament final : public ForceElement {
 public:
  // slack_length L0 [m] > 0; damping c [N·s/m] ≥ 0; fail_deflection d_fail [m] (deflection
  // past the slack length, whatever the law's variable).
  Ligament(std::string name, TissuePath path, ForceLawPtr law, LawVariable variable,
           double slack_length, double damping, std::optional<double> fail_deflection,
           PastFailure past_failure = PastFailure::kReleases);

  ElementKind kind() const override { return ElementKind::kLigament; }
  std::vector<std::string> OutputNames() const override {
    return {"length",        "slack_length",  "strain", "deflection", "force",
            "elastic_force", "damping_force", "power",  "failed",     "wrapped"};
  }
  int NumDiscreteStates() const override { return fail_ ? 1 : 0; }
  ElementEnergy Apply(const Model& model, Data& data, const double* x, double* xdot,
                      double* out) const override;
  void PostStep(const Model& model, Data& data, double* discrete,
                std::vector<ElementEvent>& events) const override;
  void StiffnessLinks(const Model& model, std::vector<StiffnessLink>& links) const override;

  double slack_length() const { return L0_; }
  const TissuePath& path() const { return path_; }
  // Elastic tension [N] at path length L [m].
  double ElasticForce(double L) const;

 private:
  double Variable(double L) const {
    return var_ == LawVariable::kStrain ? (L - L0_) / L0_ : L - L0_;
  }
  TissuePath path_;
  ForceLawPtr law_;
  LawVariable var_;
  double L0_, c_;
  std::optional<double> fail_;
  PastFailure past_failure_;
};

// Slack length L0 at which the ligament carries force F_ref [N] at path length L_ref [m]
// (bisection on the monotone law). Throws std::invalid_argument if unreachable.
double SlackLengthForReferenceForce(const ForceLaw& law, LawVariable var, double L_ref,
                                    double F_ref);

}  // namespace mjm
