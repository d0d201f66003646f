// libFuzzer target: the CSV reader (tables, measured data). Bad input must be a
// std::runtime_error naming the file and row, never a crash.
#include <cstdint>
#include <stdexcept>
#include <string>

#include "mjm/io/csv.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)mjm::ParseCsv(text, "fuzz.csv");
  } catch (const std::runtime_error&) {
  }
  return 0;
}
