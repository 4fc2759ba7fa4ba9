#include <doctest/doctest.h>

#include "cfcert/model/models.hpp"

using namespace cfcert;

TEST_CASE("the parameter table is indexed by its ids and its defaults are valid") {
  const auto& table = parameter_table();
  for (std::size_t i = 0; i < table.size(); ++i) {
    CHECK(static_cast<std::size_t>(table[i].id) == i);
    const auto q = parse_rational(table[i].default_text);
    REQUIRE(q);
    CHECK_MESSAGE(!check_parameter(table[i], *q), table[i].name);
    CHECK(find_parameter(table[i].name) == &table[i]);
  }
  CHECK(find_parameter("no_such") == nullptr);
}

TEST_CASE("defaults are the paper's values, read exactly") {
  const ParameterSet p;
  CHECK(p[ParameterId::zeta] == Rational(7));
  CHECK(p[ParameterId::zeta_min] == Rational(5));
  CHECK(p[ParameterId::tau] == Rational(8, 5));
  CHECK(p[ParameterId::tau_reaction] == Rational(1));
  CHECK(p[ParameterId::mu] == Rational(30));
  CHECK(p[ParameterId::alpha] == Rational(73, 100));
  CHECK(p[ParameterId::beta] == Rational(167, 100));
  CHECK(p[ParameterId::delta] == Rational(4));
  CHECK(p[ParameterId::tau_1] == Rational(2, 3));
}

TEST_CASE("values outside the range, and a fractional delta, are rejected") {
  const ParameterInfo& beta = parameter_info(ParameterId::beta);
  CHECK(check_parameter(beta, Rational(0)));
  CHECK(check_parameter(beta, Rational(-1)));
  CHECK(!check_parameter(beta, Rational(100)));
  CHECK(check_parameter(beta, Rational(101)));
  const ParameterInfo& delta = parameter_info(ParameterId::delta);
  CHECK(check_parameter(delta, Rational(7, 2)));
  CHECK(*check_parameter(delta, Rational(7, 2)) == "an integer in [1, 16] (integer) 1");
  CHECK(!check_parameter(parameter_info(ParameterId::sigma), Rational(0)));
}

TEST_CASE("every model is listed with the parameters it reads") {
  CHECK(model_table().size() == 8);
  for (const char* name : {"newell", "ba-newell", "bda-newell", "idm", "idm-2013", "gipps-simplified", "gipps", "krauss"})
    CHECK_MESSAGE(find_model(name), name);
  CHECK(find_model("IDM") == nullptr);
}
