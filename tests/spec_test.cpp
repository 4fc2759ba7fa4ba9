#include <doctest/doctest.h>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/spec.hpp"

using namespace cfcert;

namespace {
Spec parse(const std::string& text) { return parse_spec(parse_exact_json(text, "s.json")); }

// The InputError a spec raises: its JSON path and message.
std::pair<std::string, std::string> error_of(const std::string& text) {
  try {
    parse(text);
  } catch (const InputError& e) {
    return {e.path(), e.what()};
  }
  return {"", "no error"};
}
}  // namespace

TEST_CASE("a full spec is read exactly") {
  const Spec s = parse(R"({"model": "bda-newell", "parameters": {"beta": 1.67, "alpha": "0.73"}, "dt": 0.0001,
    "leader": {"type": "braking", "speed": 20, "decel": 3}, "simulation": {"v0": 30, "z0": 400, "T": 200}})");
  CHECK(s.model == ModelId::bda_newell);
  CHECK(s.parameters[ParameterId::beta] == Rational(167, 100));
  CHECK(s.parameters[ParameterId::alpha] == Rational(73, 100));
  CHECK(s.dt->lo == Rational(1, 10000));
  CHECK(s.leader.kind == LeaderKind::braking);
  const SimulationSetup setup = simulation_setup(s);
  CHECK(setup.duration == Rational(200));
  CHECK(setup.z0 == Rational(400));
  CHECK(spec_to_json(s)["parameters"]["beta"] == "1.67");
}

TEST_CASE("bad specs name the JSON path and what was expected") {
  CHECK(error_of(R"({"model": "newell", "colour": 1})").first == "/colour");
  CHECK(error_of(R"({"parameters": {}})").first == "/model");
  CHECK(error_of(R"({"model": "nowell"})").second.find("a model name (newell, ba-newell") != std::string::npos);
  CHECK(error_of(R"({"model": 3})").first == "/model");
  CHECK(error_of(R"({"model": "newell", "parameters": {"tau": -1}})").first == "/parameters/tau");
  CHECK(error_of(R"({"model": "newell", "parameters": {"tau": -1}})").second.find("(0, 100] s") != std::string::npos);
  // The principles' parameters (beta among them) are settable for every model; the IDM's delta is not.
  CHECK(error_of(R"({"model": "newell", "parameters": {"delta": 2}})").second.find("a parameter of model newell") !=
        std::string::npos);
  CHECK(error_of(R"({"model": "newell", "parameters": {"beta": 2}})").first.empty());
  CHECK(error_of(R"({"model": "newell", "parameters": {"betta": 2}})").first == "/parameters/betta");
  CHECK(error_of(R"({"model": "idm", "parameters": {"delta": 2.5}})").first == "/parameters/delta");
  CHECK(error_of(R"({"model": "idm", "parameters": {"zeta_min": 8}})").first == "/parameters/zeta_min");
  CHECK(error_of(R"({"model": "newell", "dt": -0.1})").first == "/dt");
  CHECK(error_of(R"({"model": "newell", "dt": 0})").first == "/dt");
  CHECK(error_of(R"({"model": "newell", "dt": {"min": 1, "max": 0.5}})").first == "/dt");
  CHECK(error_of(R"({"model": "newell", "dt": {"min": 0}})").first == "/dt/max");
  CHECK(error_of(R"({"model": "newell", "leader": {"type": "flying"}})").first == "/leader/type");
  CHECK(error_of(R"({"model": "newell", "leader": {"type": "braking", "speed": 10}})").first == "/leader/decel");
  CHECK(error_of(R"({"model": "newell", "simulation": {"v0": "fast"}})").first == "/simulation/v0");
  CHECK(error_of(R"({"model": "newell", "simulation": {"z0": 10, "z1": 3}})").first == "/simulation/z1");
  CHECK(error_of(R"([1, 2])").first == "/");
}

TEST_CASE("a dt range is accepted by the spec, and simulate asks for one value") {
  Spec s = parse(R"({"model": "newell", "dt": {"min": "0", "max": "1.6"}})");
  CHECK(s.dt->lo == Rational(0));
  CHECK(s.dt->hi == Rational(8, 5));
  CHECK_THROWS_AS(simulation_setup(s), InputError);
  apply_assignment(s, "dt=0.01");
  CHECK(simulation_setup(s).dt == Rational(1, 100));
}

TEST_CASE("--set assignments are checked like spec values") {
  Spec s = default_spec("ba-newell");
  apply_assignment(s, "alpha=1.2");
  apply_assignment(s, "v0=30");
  apply_assignment(s, "leader=constant");
  apply_assignment(s, "leader_speed=20");
  apply_assignment(s, "mu=100/3");
  CHECK(s.parameters[ParameterId::alpha] == Rational(6, 5));
  CHECK(s.parameters[ParameterId::mu] == Rational(100, 3));
  CHECK(s.leader.kind == LeaderKind::constant);
  for (const char* bad : {"alpha", "alpha=", "alpha=abc", "alpha=-1", "delta=2", "colour=3", "dt=-0.001",
                          "leader=flying", "=3", "T=-5"}) {
    Spec copy = s;
    CHECK_THROWS_AS_MESSAGE(apply_assignment(copy, bad), InputError, bad);
  }
  try {
    apply_assignment(s, "alpha=-1");
  } catch (const InputError& e) {
    CHECK(e.source() == "command line");
    CHECK(e.path() == "--set alpha");
  }
  CHECK_THROWS_AS(default_spec("nowell"), InputError);
  Spec long_run = default_spec("newell");
  apply_assignment(long_run, "dt=0.000001");
  apply_assignment(long_run, "T=1000000");
  CHECK_THROWS_AS(simulation_setup(long_run), InputError);
}

TEST_CASE("certify settings: domain, principles with premises, bounded leader, budget") {
  Spec s = parse(R"({"model": "ba-newell", "dt": {"min": 0, "max": 1.6},
    "leader": {"type": "bounded", "max_speed": 25, "max_decel": 3},
    "domain": {"v": {"min": 0, "max": 20}, "z": 30},
    "principles": {"forward-travel": {"premises": ["comfort-jam-spacing", "forward-travel"]},
                   "maximum-speed": {"constraints": ["speed-limit"]}, "speed-limit": {}},
    "budget": {"max_boxes": 100, "max_depth": 10, "time_limit": 2.5}})");
  const auto problems = certify_problems(s);
  REQUIRE(problems.size() == 3);
  // Table order, whatever the key order.
  CHECK(problems[0].principle == PrincipleId::forward_travel);
  CHECK(problems[1].principle == PrincipleId::speed_limit);
  CHECK(problems[2].principle == PrincipleId::maximum_speed);
  CHECK(problems[0].premises.size() == 2);
  CHECK(problems[1].premises == std::vector<PrincipleId>{PrincipleId::speed_limit, PrincipleId::forward_travel});
  CHECK(problems[2].options.maximum_speed_constraints == std::vector<PrincipleId>{PrincipleId::speed_limit});
  const Box& d = problems[0].domain;
  CHECK(d[static_cast<int>(Var::v)].hi == Rational(20));
  CHECK(d[static_cast<int>(Var::z)].lo == Rational(30));
  CHECK(d[static_cast<int>(Var::z)].hi == Rational(30));
  CHECK(d[static_cast<int>(Var::v_leader)].hi == Rational(25));
  CHECK(d[static_cast<int>(Var::e)].hi == Rational(8, 5));
  CHECK(problems[0].leader.kind == LeaderClass::bounded);
  CHECK(*problems[0].leader.max_decel == Rational(3));
  CHECK(s.budget.max_boxes == 100);
  CHECK(s.budget.max_depth == 10);
  // Defaults: v in [0, mu], z up to zeta + mu tau + 2 B(mu), every principle.
  const Spec plain = parse(R"({"model": "newell"})");
  const auto all = certify_problems(plain);
  CHECK(all.size() == principle_table().size());
  const Rational stop = Rational(30) + Rational(900) / (Rational(2) * *parse_rational("1.67"));
  CHECK(all[0].domain[static_cast<int>(Var::z)].hi == Rational(7) + Rational(48) + Rational(2) * stop);
}

TEST_CASE("bad certify settings name the JSON path") {
  CHECK(error_of(R"({"model": "newell", "domain": {"w": 3}})").first == "/domain/w");
  // Only v and z may leave an end open.
  CHECK(error_of(R"({"model": "newell", "domain": {"v_leader": {"min": 3}}})").first == "/domain/v_leader/max");
  CHECK(error_of(R"({"model": "newell", "domain": {"v": {"min": 3}}})").first.empty());
  CHECK(error_of(R"({"model": "newell", "domain": {"z": {"min": 9, "max": 8}}})").first == "/domain/z");
  CHECK(error_of(R"({"model": "newell", "principles": []})").first == "/principles");
  CHECK(error_of(R"({"model": "newell", "principles": "all"})").first == "/principles");
  CHECK(error_of(R"({"model": "newell", "principles": ["speed-limit", "speed-limit"]})").first == "/principles/1");
  CHECK(error_of(R"({"model": "newell", "principles": {"speed-limit": {"premises": ["maximum-speed"]}}})").first ==
        "/principles/speed-limit/premises/0");
  CHECK(error_of(R"({"model": "newell", "principles": {"maximum-speed": {"constraints": ["forward-travel"]}}})")
            .first == "/principles/maximum-speed/constraints/0");
  CHECK(error_of(R"({"model": "newell", "principles": {"speed-limit": {"constraints": []}}})").first ==
        "/principles/speed-limit/constraints");
  CHECK(error_of(R"({"model": "newell", "leader": {"type": "constant", "max_speed": 3}})").first == "/leader/max_speed");
  CHECK(error_of(R"({"model": "newell", "budget": {"max_boxes": 0.5}})").first == "/budget/max_boxes");
  CHECK(error_of(R"({"model": "newell", "budget": {"time_limit": -1}})").first == "/budget/time_limit");
}

TEST_CASE("a domain may leave an end of v or z open: the claim reaches to infinity, the search keeps a window") {
  const Spec s = parse(R"({"model": "newell", "parameters": {"mu": 30}, "domain": {"z": {"min": 7}, "v": {"max": 30}}})");
  CHECK(s.domain_unbounded.above[static_cast<int>(Var::z)]);
  CHECK(s.domain_unbounded.below[static_cast<int>(Var::v)]);
  CHECK_FALSE(s.domain_unbounded.below[static_cast<int>(Var::z)]);
  const Box d = certify_domain(s);
  CHECK(d[static_cast<int>(Var::z)].lo == Rational(7));
  CHECK(Rational(7) < d[static_cast<int>(Var::z)].hi);  // the default's end
  CHECK(d[static_cast<int>(Var::v)].hi == Rational(30));
  for (const auto& p : certify_problems(s)) CHECK(p.unbounded.above[static_cast<int>(Var::z)]);
  // Past the default's end: one end's size beyond the given end.
  const Spec far = parse(R"({"model": "newell", "domain": {"z": {"min": 5000}}})");
  CHECK(certify_domain(far)[static_cast<int>(Var::z)].hi == Rational(10000));
  // Written back as given.
  const nlohmann::json j = spec_to_json(s);
  CHECK(j["domain"]["z"] == nlohmann::json({{"min", "7"}}));
  // Only v and z; the given end within the variable's valid range; not
  // with a ranging jam spacing assumed (z is then a gap).
  CHECK(error_of(R"({"model": "newell", "domain": {"dawdle": {"min": 0}}})").first == "/domain/dawdle/max");
  CHECK(error_of(R"({"model": "newell", "domain": {"z": {"min": -2000000}}})").first == "/domain/z/min");
  CHECK(error_of(R"({"model": "newell", "domain": {"z": {"min": 7, "step": 1}}})").first == "/domain/z/step");
  std::string refused;
  try {
    certify_problems(parse(R"({"model": "newell", "parameters": {"zeta": {"min": 6, "max": 8}}, "domain": {"z": {"min": 0}, "v": {"min": 0, "max": 30}},
                               "principles": {"comfort-jam-spacing": {"premises": ["comfort-jam-spacing"]}}})"));
  } catch (const InputError& e) {
    refused = e.path() + ": " + e.expected();
  }
  CHECK(refused.find("/domain/z: both ends of z") == 0);
}
