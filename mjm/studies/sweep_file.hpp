// The sweep file of `mjm sweep` (docs/user-guide.md): base case, sampling, parameters and
// outputs, checked against the base case.
#pragma once

#include <string>

#include "mjm/studies/sweep.hpp"

namespace mjm::sweep {

// Reads a sweep file. Throws InputError (FILE:LINE:COL: message).
Spec ReadSpec(const std::string& path);

}  // namespace mjm::sweep
