// Formulas from a spec: the parser (its errors point at the column), `let`
// definitions in dependency order, and evaluation on every number type with
// rigorous enclosures of exp, log and tanh.
#include <doctest/doctest.h>

#include <cmath>

#include "cfcert/formula/evaluate.hpp"

using namespace cfcert;
using namespace cfcert::formula;

namespace {

const std::vector<std::string> names = {"v", "z", "v_L", "e", "zeta", "tau", "mu", "alpha", "beta"};

// v = 10, z = 30, v_L = 12, e = 0.5, zeta = 7, tau = 1.6, mu = 30, alpha = 0.73, beta = 1.67
template <class N> std::vector<N> point() {
  std::vector<N> out;
  for (const char* q : {"10", "30", "12", "0.5", "7", "1.6", "30", "0.73", "1.67"}) out.push_back(num::lift<N>(*parse_rational(q)));
  return out;
}

FormulaError error_of(const std::string& text) {
  try {
    parse(text, names);
  } catch (const FormulaError& e) {
    return e;
  }
  FAIL("no error for " << text);
  return FormulaError("", 0, "", "");
}

}  // namespace

TEST_CASE("a formula is read exactly and evaluates as written") {
  const Formula f = parse("min(mu, v + e * alpha * (1 - v/mu), (z - zeta) / tau)", names);
  // v + e alpha (1 - v/mu) = 10 + 0.5 * 0.73 * (2/3) = 10.24333...; (z - zeta)/tau = 14.375.
  const auto exact = evaluate(f, point<RationalInterval>());
  CHECK(certainly(exact.defined));
  CHECK(exact.value.lower() == Rational(10) + Rational(73, 100) * Rational(1, 2) * Rational(2, 3));
  CHECK(exact.value.is_point());
  const auto d = evaluate(f, point<double>());
  CHECK(d.value == doctest::Approx(10.243333333));
  const auto i = evaluate(f, point<Interval>());
  CHECK(i.value.inf() <= d.value);
  CHECK(d.value <= i.value.sup());
  // Precedence: unary minus, powers, products, sums, comparisons, not, and, or.
  CHECK(evaluate(parse("-v^2 + 2*3^2", names), point<double>()).value == -100 + 18);
  CHECK(evaluate(parse("2^-2", names), point<double>()).value == 0.25);
  CHECK(evaluate(parse("if(v < z and not z < v_L or e > 1, 1, 2)", names), point<double>()).value == 1);
  CHECK(evaluate(parse("if(v > z or e > 1, 1, 2)", names), point<double>()).value == 2);
  CHECK(evaluate(parse("abs(v - z) + max(1, 2, 3)", names), point<double>()).value == 23);
  CHECK(evaluate(parse("0.73", names), point<RationalInterval>()).value.lower() == Rational(73, 100));
  CHECK(evaluate(parse("1e-4", names), point<RationalInterval>()).value.lower() == Rational(1, 10000));
}

TEST_CASE("undefined is reported, never a NaN") {
  const auto at = point<double>();
  CHECK(certainly_not(evaluate(parse("1 / (z - 30)", names), at).defined));
  CHECK(certainly_not(evaluate(parse("sqrt(zeta - z)", names), at).defined));
  CHECK(certainly_not(evaluate(parse("log(zeta - z)", names), at).defined));
  CHECK(certainly_not(evaluate(parse("(z - 30)^-2", names), at).defined));
  CHECK(certainly(evaluate(parse("sqrt(z - zeta) + log(z)", names), at).defined));
  // An enclosure across 0: possibly undefined; intervals then enclose the
  // quotients where defined (the whole line), exact rationals refuse.
  std::vector<Interval> box = point<Interval>();
  box[1] = Interval(29, 31);
  const auto q = evaluate(parse("1 / (z - 30)", names), box);
  CHECK(!certainly(q.defined));
  CHECK(!certainly_not(q.defined));
  CHECK(q.value.inf() == -INFINITY);
  std::vector<RationalInterval> exact_box = point<RationalInterval>();
  exact_box[1] = RationalInterval(Rational(29), Rational(31));
  CHECK_THROWS_AS(evaluate(parse("1 / (z - 30)", names), exact_box), std::domain_error);
  const auto l = evaluate(parse("log(z - 30)", names), box);
  CHECK(!certainly(l.defined));
  CHECK(l.value.inf() == -INFINITY);
  CHECK(l.value.sup() >= std::log(1.0));
}

TEST_CASE("exp, log and tanh are enclosed rigorously on every enclosure type") {
  for (const char* text : {"exp(e)", "log(z)", "tanh(v - z / 2)", "tanh(0.3 * (z - 25)) + 1"}) {
    CAPTURE(text);
    const Formula f = parse(text, names);
    const double d = evaluate(f, point<double>()).value;
    const long double precise = [&] {
      const std::string s = text;
      if (s == "exp(e)") return std::exp(0.5L);
      if (s == "log(z)") return std::log(30.0L);
      if (s == "tanh(v - z / 2)") return std::tanh(-5.0L);
      return std::tanh(1.5L) + 1;
    }();
    const Interval i = evaluate(f, point<Interval>()).value;
    CHECK(static_cast<long double>(i.inf()) <= precise);
    CHECK(precise <= static_cast<long double>(i.sup()));
    CHECK(i.sup() - i.inf() <= 4e-15 * std::max(1.0, std::fabs(d)));
    const RationalInterval r = evaluate(f, point<RationalInterval>()).value;
    CHECK(to_nearest_double(r.lower()) <= d + 1e-15);
    CHECK(d - 1e-15 <= to_nearest_double(r.upper()));
    CHECK(to_nearest_double(r.upper() - r.lower()) < 1e-30);
    CHECK(r.lower() < r.upper());  // irrational: never a point
  }
  // Increasing on a wide box: [f(lo), f(hi)].
  std::vector<Interval> box = point<Interval>();
  box[0] = Interval(-1, 2);
  const Interval t = evaluate(parse("tanh(v)", names), box).value;
  CHECK(t.inf() <= std::tanh(-1.0));
  CHECK(t.sup() >= std::tanh(2.0));
  CHECK(t.inf() > -0.77);
}

TEST_CASE("if on an undecided condition takes both branches") {
  std::vector<Interval> box = point<Interval>();
  box[0] = Interval(5, 15);  // v < 10 undecided
  const Interval x = evaluate(parse("if(v < 10, 1, 3)", names), box).value;
  CHECK(x.inf() == 1);
  CHECK(x.sup() == 3);
}

TEST_CASE("a bad formula names its column and what was expected") {
  CHECK(error_of("v + * z").column() == 5);
  CHECK(error_of("v + * z").expected() == "a number, a name or '('");
  CHECK(error_of("min(v)").expected() == "min with at least 2 arguments");
  CHECK(error_of("sqrt(v, z)").found() == "2");
  CHECK(error_of("v ^ 0.5").column() == 5);
  CHECK(std::string(error_of("v ^ 0.5").expected()).find("integer exponent") != std::string::npos);
  CHECK(error_of("v ^ z").column() == 5);
  CHECK(error_of("zeeta + 1").expected() == "a known name; did you mean zeta?");
  CHECK(error_of("zeeta + 1").column() == 1);
  CHECK(error_of("tahn(v)").expected().find("did you mean tanh?") != std::string::npos);
  CHECK(error_of("(v + z").column() == 7);
  CHECK(error_of("v + z)").column() == 6);
  CHECK(error_of("v $ z").column() == 3);
  CHECK(error_of("v < z").expected() == "a number-valued formula");
  CHECK(error_of("if(v, 1, 2)").expected().find("a condition") == 0);
  CHECK(error_of("(v < z) + 1").expected() == "a number here");
  CHECK(error_of("a < b < c").column() == 1);  // a is unknown
  CHECK(error_of("v < z < e").column() == 7);
  CHECK(error_of("").expected() == "a number, a name or '('");
  CHECK(error_of(std::string(5000, '1')).column() == max_formula_length + 1);
  CHECK(error_of(std::string(200, '(') + "v" + std::string(200, ')')).expected().find("nested") != std::string::npos);
  // The message shows the text with a caret under the column.
  const std::string message = error_of("v + * z").what();
  CHECK(message == "column 5: expected a number, a name or '(', got \"*\"\n  v + * z\n      ^");
}

TEST_CASE("let definitions: dependencies first, cycles refused") {
  const auto defs = parse_definitions({{"a", "k * gap + 1"}, {"gap", "z - zeta - tau * v"}, {"k", "0.23"}}, names);
  REQUIRE(defs.order.size() == 3);
  CHECK(defs.order[2] == "a");  // a uses both others
  // Evaluate in order: slot names.size() + k holds definition k.
  std::vector<double> slots = point<double>();
  for (const auto& f : defs.formulas) slots.push_back(evaluate(f, slots).value);
  CHECK(slots.back() == doctest::Approx(0.23 * (30 - 7 - 16) + 1));
  try {
    parse_definitions({{"a", "b + 1"}, {"b", "c * 2"}, {"c", "a - v"}}, names);
    FAIL("a cycle was accepted");
  } catch (const FormulaError& e) {
    CHECK(e.found().find("the cycle a -> b -> c -> a") == 0);
  }
  CHECK_THROWS_AS(parse_definitions({{"v", "1"}}, names), FormulaError);  // shadows a variable
  CHECK_THROWS_AS(parse_definitions({{"a", "a"}}, names), FormulaError);
}

TEST_CASE("to_text gives a formula that parses to the same tree") {
  for (const char* text : {"min(mu, v + e * alpha * (1 - v/mu))", "if(v < 10 and not z >= 3, -v^2, tanh(z) / 2)",
                           "max(0, v - e * beta) - abs(v_L - v) ^ 3"}) {
    const Formula a = parse(text, names);
    const Formula b = parse(to_text(a, names), names);
    CHECK(to_text(a, names) == to_text(b, names));
    CHECK(evaluate(a, point<double>()).value == evaluate(b, point<double>()).value);
  }
}
