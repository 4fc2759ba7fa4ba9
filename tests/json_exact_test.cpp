#include <doctest/doctest.h>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/json_exact.hpp"

using namespace cfcert;

TEST_CASE("numbers keep their literal text, at their JSON pointer") {
  const ExactJson doc = parse_exact_json(R"({"a": 0.73, "b": [1, 2.50, {"c": 1e-4}], "d/e": 0.1, "big": 123456789012345678901234567890})", "t.json");
  CHECK(exact_number(doc, doc.value["a"], "/a") == Rational(73, 100));
  CHECK(exact_number(doc, doc.value["b"][1], "/b/1") == Rational(5, 2));
  CHECK(exact_number(doc, doc.value["b"][2]["c"], "/b/2/c") == Rational(1, 10000));
  CHECK(exact_number(doc, doc.value["d/e"], "/d~1e") == Rational(1, 10));
  CHECK(exact_number(doc, doc.value["b"][0], "/b/0") == Rational(1));
  CHECK(exact_number(doc, doc.value["big"], "/big") == *parse_rational("123456789012345678901234567890"));
}

TEST_CASE("numeric strings are exact too; other values are rejected with the path") {
  const ExactJson doc = parse_exact_json(R"({"a": "100/3", "b": true, "c": "fast"})", "t.json");
  CHECK(exact_number(doc, doc.value["a"], "/a") == Rational(100, 3));
  try {
    exact_number(doc, doc.value["c"], "/c");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.source() == "t.json");
    CHECK(e.path() == "/c");
    CHECK(std::string(e.what()).find("\"fast\"") != std::string::npos);
  }
  CHECK_THROWS_AS(exact_number(doc, doc.value["b"], "/b"), InputError);
}

TEST_CASE("syntax errors name the line and column; duplicate keys are errors") {
  try {
    parse_exact_json("{\n  \"a\": 1,\n  \"b\": ]\n}", "bad.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.source() == "bad.json:3:8");
  }
  try {
    parse_exact_json(R"({"x": {"a": 1, "a": 2}})", "dup.json");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).find("duplicate key \"a\" in the object at /x") != std::string::npos);
  }
  CHECK_THROWS_AS(parse_exact_json("", "empty.json"), InputError);
  CHECK_THROWS_AS(read_exact_json_file("/nonexistent/spec.json"), InputError);
}
