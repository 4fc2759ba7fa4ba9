// libFuzzer target: the spec reader (exact JSON, then the spec's keys,
// ranges and cross-checks, then the problems certify would pose). Any
// input must end in a spec or an InputError: never a crash, a hang or
// another exception.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/spec.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const cfcert::Spec spec = cfcert::parse_spec(cfcert::parse_exact_json(text, "fuzz"));
    (void)cfcert::certify_problems(spec);
    (void)cfcert::spec_to_json(spec).dump();
  } catch (const cfcert::InputError&) {
  }
  return 0;
}
