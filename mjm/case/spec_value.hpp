// The numbers of a parsed case that a study sets in the spec itself (a copy of it) rather than in
// the case's text, which would then be parsed again: each named by the dotted path that the case
// file gives it ("tissues.ALL_C4C5.damping", "tissues.C5C6.stiffness.4", "bodies.head.mass",
// "bodies.head.position.0", "contacts.druj.friction", "gravity.2", "settings.t_end"), and carrying
// the dimension and sign rule the reader applies to it, so that a value set here is the one the
// reader would read from the same text, bit for bit (tests/studies/test_case_variants.cpp checks
// every one against the reader on the cases). The tissue types name their own values beside their
// parse (TissueType::value).
#pragma once

#include <string>
#include <vector>

#include "mjm/case/units.hpp"
#include "mjm/core/input_error.hpp"

namespace mjm {

struct CaseSpec;

struct SpecValue {
  enum class Rule { kAny, kPositive, kNonNegative };  // the reader's check of the key
  double* value = nullptr;  // in the spec it was found in; null: the path names no typed value
  Dimension dim;
  Rule rule = Rule::kAny;
  explicit operator bool() const { return value != nullptr; }
};

// The typed value at path in spec (null when the path names none: a key the spec keeps in another
// form, such as a Hunt–Crossley radius, a time function or a 6×6 matrix). The path must
// name a value the case file gives (a study checks this in the case's tree): an absent optional
// key has no place here.
SpecValue FindSpecValue(CaseSpec& spec, const std::string& path);

// Reads text ("number [unit]") as the reader reads v's key (the unit's dimension, the sign rule)
// and stores it. Throws InputError with the reader's message, placed at mark of file and naming
// the path.
void SetSpecValue(const SpecValue& v, const std::string& text, const std::string& file, Mark mark,
                  const std::string& path);

// "a.b.c" → {"a", "b", "c"}
std::vector<std::string> SplitPath(const std::string& path);

}  // namespace mjm
