// libFuzzer target: exact numbers, as decimal or fraction text and as JSON
// literals. parse_rational either gives the exact value or nothing; a JSON
// number is read from its literal text, never through a double, so the two
// must agree wherever both read one.
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/number/rational.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;  // longer literals only cost time
  const std::string text(reinterpret_cast<const char*>(data), size);
  const auto direct = cfcert::parse_rational(text);
  try {
    const cfcert::ExactJson doc = cfcert::parse_exact_json("[" + text + "]", "fuzz");
    if (doc.value.is_array() && doc.value.size() == 1 && doc.value[0].is_number()) {
      const cfcert::Rational q = cfcert::exact_number(doc, doc.value[0], "/0");
      if (direct && !(*direct == q)) std::abort();  // the same literal, two values
    }
  } catch (const cfcert::InputError&) {
  }
  return 0;
}
