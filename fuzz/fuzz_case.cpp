// libFuzzer target: the YAML case parser and compiler on arbitrary text. Any input must end in
// a parsed case or an InputError (one line for the user), never a crash, hang or other throw.
#include <cstdint>
#include <string>

#include "mjm/case/case_spec.hpp"
#include "mjm/core/input_error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mjm::CaseSpec spec = mjm::ParseCaseString(text, "fuzz.yaml", MJM_FUZZ_BASE);
    if (!spec.surrogate.present) (void)mjm::Compile(spec);
  } catch (const mjm::InputError&) {
  }
  return 0;
}
