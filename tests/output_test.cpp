// What a person reads: sides of a failed inequality as its formula reads
// them, readable numbers, XML text from any bytes, JUnit names.
#include <doctest/doctest.h>

#include <map>

#include "cfcert/io/junit.hpp"
#include "cfcert/io/readable.hpp"
#include "cfcert/io/simulation_report.hpp"
#include "cfcert/io/xml.hpp"
#include "cfcert/principle/principles.hpp"

using namespace cfcert;

namespace {

// The relation a formula text states (after "=>" when it has a premise).
std::string relation_in(std::string formula) {
  if (const auto k = formula.find("=>"); k != std::string::npos) formula = formula.substr(k + 2);
  for (const char* r : {" >= ", " <= ", " > ", " < "})
    if (formula.find(r) != std::string::npos) return std::string(r).substr(1, std::string(r).size() - 2);
  return "";
}

std::string left_text(std::string formula) {
  if (const auto k = formula.find("=>"); k != std::string::npos) formula = formula.substr(k + 2);
  const std::string r = " " + relation_in(formula) + " ";
  std::string left = formula.substr(0, formula.find(r));
  while (!left.empty() && left.front() == ' ') left.erase(left.begin());
  return left;
}

}  // namespace

TEST_CASE("every obligation's sides are its formula's left and right, with its relation") {
  const ParameterSet set;
  const Params<double> p = lift_params<double>(set);
  // A transition with distinct values everywhere, so a swapped side shows.
  Transition<double> t{State<double>{12.5, 40.25, 3.0}, 0.5, 13.75, 2.0};
  t.v_next2 = 14.5, t.v_leader_next2 = 1.5;
  // What each left side the formulas use is, computed here on its own.
  const std::map<std::string, double> lefts = {
      {"z(t+e)", t.now.z + t.e * (t.v_leader_next - t.v_next)},
      {"v(t+e)", t.v_next},
      {"v(t+2e) - 2 v(t+e) + v(t)", t.v_next2 - 2 * t.v_next + t.now.v},
  };
  int checked = 0;
  for (const auto& info : principle_table()) {
    for (const auto& o : obligations(info.id, p, t)) {
      if (o.definedness) continue;
      CAPTURE(info.name);
      CAPTURE(o.formula);
      const auto sides = formula_sides(o);
      CHECK(std::string(sides.relation) == relation_in(o.formula));
      const auto left = lefts.find(left_text(o.formula));
      if (left != lefts.end()) {
        CHECK(sides.left == doctest::Approx(left->second));
        ++checked;
      }
      // The slack is >= 0 exactly where "left relation right" holds.
      const bool reads_true = std::string(sides.relation) == ">=" ? sides.left >= sides.right
                              : std::string(sides.relation) == ">" ? sides.left > sides.right
                              : std::string(sides.relation) == "<=" ? sides.left <= sides.right
                                                                     : sides.left < sides.right;
      CHECK(reads_true == certainly(o.conclusion.holds()));
    }
  }
  CHECK(checked >= 10);  // every principle with a v(t+e), z(t+e) or jerk left side
  // Speed limit at v(t+e) = 31 > mu = 30: the formula's left is 31.
  Transition<double> fast{State<double>{30, 100, 0}, 1, 31, 0};
  const auto o = obligations(PrincipleId::speed_limit, p, fast).front();
  CHECK(formula_sides(o).left == 31);
  CHECK(formula_sides(o).right == 30);
  CHECK(o.conclusion.margin() == -1);
}

TEST_CASE("the jerk formula is in its own units: the second difference against e^2 j_max") {
  const Params<double> p = lift_params<double>(ParameterSet());
  Transition<double> t{State<double>{10, 50, 0}, 0.1, 10.2, 0};
  t.v_next2 = 10.5;  // second difference 0.1
  const auto obs = obligations(PrincipleId::bounded_jerk, p, t);
  const auto upper = formula_sides(obs.at(0));
  CHECK(upper.left == doctest::Approx(0.1));
  CHECK(upper.right == doctest::Approx(0.01 * p.jerk_max));
  CHECK(std::string(obs.at(0).formula).find("e^2 j_max") != std::string::npos);
  CHECK(std::string(obs.at(0).formula).find("/ e^2") == std::string::npos);
}

TEST_CASE("readable numbers: the digits that matter, exact when short, '~' when not") {
  CHECK(readable(Rational(73, 100)) == "0.73");
  CHECK(readable(Rational(30)) == "30");
  CHECK(readable(Rational(100, 3)) == "~33.33333");
  CHECK(readable(Rational(1190881, 1503)) == "~792.336");
  CHECK(readable(*parse_rational("0.0001")) == "0.0001");
  CHECK(readable(124.99900000000001) == "124.999");
  CHECK(readable(-44.8) == "-44.8");
  CHECK(readable(1.5e-7) == "1.5e-7");
  CHECK(readable(0.0) == "0");
  CHECK(readable(-0.0) == "0");
  CHECK(readable(RationalInterval(Rational(9000671, 1000000), Rational(9000671000001, 1000000000000))) == "~9.000671");
  CHECK(readable(RationalInterval(Rational(1), Rational(2))) == "[1, 2]");
  CHECK(readable(Bounds{7, 7}) == "7");
  CHECK(count_of(1, "box", "boxes") == "1 box");
  CHECK(count_of(0, "box", "boxes") == "0 boxes");
  CHECK(count_of(2, "cell", "cells") == "2 cells");
}

TEST_CASE("format_double: the shortest round trip, in plain notation where short") {
  CHECK(format_double(0.0001) == "0.0001");
  CHECK(format_double(0.1) == "0.1");
  CHECK(format_double(1e300) == "1e+300");
  CHECK(std::stod(format_double(0.1 + 0.2)) == 0.1 + 0.2);
  CHECK(format_double(124.999) == "124.999");
}

TEST_CASE("XML text from any bytes: invalid UTF-8 becomes U+FFFD, valid UTF-8 stays") {
  CHECK(valid_utf8("idm.json") == "idm.json");
  CHECK(valid_utf8("\xff.json") == "\xEF\xBF\xBD.json");
  CHECK(valid_utf8("caf\xC3\xA9") == "caf\xC3\xA9");                     // é
  CHECK(valid_utf8("\xC3") == "\xEF\xBF\xBD");                           // cut short
  CHECK(valid_utf8("\xC0\xAF") == "\xEF\xBF\xBD\xEF\xBF\xBD");           // overlong
  CHECK(valid_utf8("\xED\xA0\x80") == "\xEF\xBF\xBD\xEF\xBF\xBD\xEF\xBF\xBD");  // a surrogate
  CHECK(valid_utf8("\xF0\x9F\x9A\x97") == "\xF0\x9F\x9A\x97");           // U+1F697
  CHECK(xml_escape("a<\xfe>&\x01") == "a&lt;\xEF\xBF\xBD&gt;&amp;\xEF\xBF\xBD");  // no byte just dropped
  CHECK(xml_attribute("a\nb\tc\r") == "a&#10;b&#9;c&#13;");
  CHECK(xml_escape("a\nb") == "a\nb");
}

TEST_CASE("JUnit classnames carry no path dots") {
  CHECK(junit_classname("specs/idm-all-time.json") == "cfcert.idm-all-time");
  CHECK(junit_classname("params/v1.2/idm.v2.json") == "cfcert.idm_v2");
  const std::string ts = junit_timestamp();
  CHECK(ts.size() == 19);
  CHECK(ts[10] == 'T');
  CHECK(!host_name().empty());
}

TEST_CASE("readable at any magnitude, and two sides told apart") {
  CHECK(readable(*parse_rational("-3e-329")) == "~-3e-329");
  CHECK(readable(*parse_rational("1e-330")) == "~1e-330");
  CHECK(decimal_text(*parse_rational("-3e-329")) == "-3e-329");
  CHECK(decimal_text(Rational(1, 3)) == "0.3333333333333333");
  CHECK(readable(Rational(0)) == "0");
  const Bounds lhs{31.38998616855, 31.38998616865}, rhs{31.38998617467, 31.38998617477};
  const auto [l, r] = readable_apart(lhs, rhs);
  CHECK(l != r);
  CHECK(l.size() < 30);
  CHECK(unit_suffix("1") == "");
  CHECK(unit_suffix("m/s") == " m/s");
}
