// libFuzzer target: the certificate reader. Any input must end in a
// certificate or an InputError.
#include <cstddef>
#include <cstdint>
#include <string>

#include "cfcert/io/certificate.hpp"
#include "cfcert/io/errors.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    (void)cfcert::parse_certificate(cfcert::parse_exact_json(text, "fuzz"));
  } catch (const cfcert::InputError&) {
  }
  return 0;
}
