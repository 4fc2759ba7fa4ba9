// Custom models (formulas in the spec): compiled errors point at the
// definition and column; the update agrees with the built-in it restates on
// every number type; the symbolic DAG (exp, log, tanh, if) evaluates as the
// direct evaluation does; undefinedness and phases.
#include <doctest/doctest.h>

#include <cmath>
#include <random>

#include "cfcert/model/builtin_formulas.hpp"
#include "cfcert/model/models.hpp"
#include "cfcert/io/json_exact.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/number/expr_eval.hpp"

using namespace cfcert;

namespace {

ParameterSet with_model(const std::string& json_text) {
  const ExactJson doc = parse_exact_json(json_text, "test");
  auto m = read_custom_model(doc, doc.value, "");
  ParameterSet ps;
  use_custom_model(ps, m);
  return ps;
}

CustomModelError compile_error(CustomModelSource s) {
  try {
    compile_custom_model(std::move(s));
  } catch (const CustomModelError& e) {
    return e;
  }
  FAIL("no error");
  return CustomModelError("", "", "");
}

template <class N> N range(int lo, int hi) {
  if constexpr (std::is_same_v<N, RationalInterval>) return RationalInterval(Rational(lo), Rational(hi));
  else return N(lo, hi);
}

template <class N> State<N> lift_state(double v, double z, double vl) {
  return {num::lift<N>(rational_from_double(v)), num::lift<N>(rational_from_double(z)), num::lift<N>(rational_from_double(vl))};
}

}  // namespace

TEST_CASE("a bad definition names its place and, in a formula, its column") {
  CustomModelSource s;
  s.name = "m";
  s.update = "v + e * alpah";
  auto e = compile_error(s);
  CHECK(e.pointer() == "/update");
  CHECK(e.column() == 9);
  CHECK(e.expected().find("did you mean") != std::string::npos);
  CHECK(e.caret().find('^') != std::string::npos);

  s.update = "v ^ 0.5";
  CHECK(compile_error(s).expected().find("integer exponent") != std::string::npos);
  s.update = "min(v)";
  CHECK(compile_error(s).expected() == "min with at least 2 arguments");

  s.update = "a";
  s.lets = {{"a", "b + 1"}, {"b", "a * 2"}};
  e = compile_error(s);
  CHECK(e.pointer() == "/let/a");
  CHECK(e.found().find("the cycle a -> b -> a") != std::string::npos);

  s.lets = {{"a", "sqrt(z, v)"}};
  e = compile_error(s);
  CHECK(e.pointer() == "/let/a");
  CHECK(e.column() > 0);

  s.lets.clear();
  for (int i = 0; i < 65; ++i) s.lets.push_back({"d" + std::to_string(i), "1"});
  CHECK(compile_error(s).pointer() == "/let");
  s.lets = {{"tau", "1"}};
  CHECK(compile_error(s).pointer() == "/let/tau");  // a table parameter's name
  s.lets = {};
  s.parameters = {{"k", "1", "", Rational(5), Rational(0), Rational(1)}};
  CHECK(compile_error(s).pointer() == "/parameters/k/default");
  s.parameters = {};
  s.update = "v";
  s.phases = {{"braking", "v_next + 1"}};
  CHECK(compile_error(s).pointer() == "/phases/braking");
}

TEST_CASE_TEMPLATE("each built-in's formula gives its update (enclosures to the last bit)", N, double, Interval, RationalInterval) {
  std::mt19937 rng(20261215);
  std::uniform_real_distribution<double> speed(0, 35), spacing(-5, 200);
  for (const auto& info : model_table()) {
    ParameterSet custom = with_model(builtin_formula(info.id));
    const ParameterSet built;
    const Params<N> pc = lift_params<N>(custom), pb = lift_params<N>(built);
    const N e = num::lift<N>(Rational(1, 10));
    for (int i = 0; i < 200; ++i) {
      const State<N> s = lift_state<N>(speed(rng), spacing(rng), speed(rng));
      const N eta = num::lift<N>(Rational(i % 3, 2));
      const Update<N> a = evaluate(info.id, pb, s, e, eta), b = evaluate(ModelId::custom, pc, s, e, eta);
      CAPTURE(info.name);
      CHECK(certainly(a.defined) == certainly(b.defined));
      CHECK(certainly_not(a.defined) == certainly_not(b.defined));
      if (!certainly(a.defined)) continue;
      if constexpr (std::is_same_v<N, double>) {
        // Doubles round sqrt(alpha beta) from the exact product in the
        // built-in IDM, from the rounded one in the formula: an ulp or so.
        CHECK(std::fabs(a.v_next - b.v_next) <= 1e-12 * std::max(1.0, std::fabs(a.v_next)));
      } else {
        CHECK(num::lower(a.v_next) == num::lower(b.v_next));
        CHECK(num::upper(a.v_next) == num::upper(b.v_next));
      }
    }
  }
}

TEST_CASE("the symbolic form of a formula with exp, log, tanh and if evaluates as the formula does") {
  const ParameterSet ps = with_model(R"j({"name": "t", "parameters": {"k": {"default": 0.4}},
    "let": {"V": "6.75 + 7.91 * tanh(0.13 * (z - 5) - 1.57)", "w": "if(v < 10 and not z > 100, exp(-v / 10), log(z))"},
    "update": "v + e * k * (V - v) + e * w"})j");
  sym::Program program;
  sym::ScopedProgram scope(program);
  const Params<sym::Expr> pe = lift_params<sym::Expr>(ps);
  const Update<sym::Expr> u =
      evaluate(ModelId::custom, pe, State<sym::Expr>{sym::Expr::variable(0), sym::Expr::variable(1), sym::Expr::variable(2)},
               sym::Expr::variable(3), sym::Expr(0));
  const sym::Evaluator<Interval> iv(program);
  const sym::Evaluator<Grad<Interval>> gv(program);
  const Params<Interval> pi = lift_params<Interval>(ps);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> speed(0, 30), spacing(1, 200);
  for (int i = 0; i < 300; ++i) {
    const double v = speed(rng), z = spacing(rng);
    const std::vector<Interval> x = {Interval(v), Interval(z), Interval(0), Interval(0.1)};
    std::vector<Interval> values;
    REQUIRE(iv.run(x, values) == sym::EvalStatus::ok);
    const Interval direct = evaluate(ModelId::custom, pi, State<Interval>{Interval(v), Interval(z), Interval(0)}, Interval(0.1), Interval(0)).v_next;
    const Interval dag = values[static_cast<std::size_t>(u.v_next.id)];
    CHECK(dag.inf() <= direct.sup());
    CHECK(direct.inf() <= dag.sup());
    // A slope away from the if's boundary: close to a central difference.
    if (std::fabs(v - 10) > 0.5 && std::fabs(z - 100) > 0.5) {
      std::vector<Grad<Interval>> gx = {Grad<Interval>::variable(Interval(v), 0, 4), Grad<Interval>::variable(Interval(z), 1, 4),
                                        Grad<Interval>::constant(Interval(0)), Grad<Interval>::constant(Interval(0.1))};
      std::vector<Grad<Interval>> g;
      REQUIRE(gv.run(gx, g) == sym::EvalStatus::ok);
      const double h = 1e-6;
      auto at = [&](double vv, double zz) {
        return num::approx(evaluate(ModelId::custom, pi, State<Interval>{Interval(vv), Interval(zz), Interval(0)}, Interval(0.1), Interval(0)).v_next);
      };
      const Grad<Interval>& d = g[static_cast<std::size_t>(u.v_next.id)];
      CHECK(std::fabs(num::approx(d.partial(0)) - (at(v + h, z) - at(v - h, z)) / (2 * h)) < 1e-5);
      CHECK(std::fabs(num::approx(d.partial(1)) - (at(v, z + h) - at(v, z - h)) / (2 * h)) < 1e-5);
    }
  }
  // Across the if's boundary no slope is claimed.
  std::vector<Grad<Interval>> gx = {Grad<Interval>::variable(Interval(9, 11), 0, 4), Grad<Interval>::variable(Interval(50), 1, 4),
                                    Grad<Interval>::constant(Interval(0)), Grad<Interval>::constant(Interval(0.1))};
  std::vector<Grad<Interval>> g;
  CHECK(gv.run(gx, g) == sym::EvalStatus::failed);
  std::vector<Interval> values;
  REQUIRE(iv.run({Interval(9, 11), Interval(50), Interval(0), Interval(0.1)}, values) == sym::EvalStatus::ok);
  const Interval hull = values[static_cast<std::size_t>(u.v_next.id)];
  for (double v : {9.0, 9.99, 10.0, 10.5, 11.0}) {
    const Interval p = evaluate(ModelId::custom, pi, State<Interval>{Interval(v), Interval(50), Interval(0)}, Interval(0.1), Interval(0)).v_next;
    CHECK(hull.inf() <= p.inf());
    CHECK(p.sup() <= hull.sup());
  }
}

TEST_CASE_TEMPLATE("a formula is undefined where it divides by 0 or takes log of a number <= 0", N, Interval, RationalInterval) {
  const ParameterSet ps = with_model(R"j({"name": "t", "update": "v + e * log(z - zeta) / (z - 20)"})j");
  const Params<N> p = lift_params<N>(ps);
  const N e = num::lift<N>(Rational(1, 10)), zero(0);
  auto at = [&](const N& z) { return evaluate(ModelId::custom, p, State<N>{N(5), z, zero}, e, zero); };
  CHECK(certainly_not(at(N(6)).defined));   // log of -1
  CHECK(certainly_not(at(N(20)).defined));  // division by 0
  CHECK(certainly(at(N(30)).defined));
  const Update<N> straddle = at(range<N>(6, 8));    // log's argument in [-1, 1]
  CHECK(!certainly(straddle.defined));
  CHECK(!certainly_not(straddle.defined));
  CHECK(straddle.issue == DomainIssue::formula_undefined);
  CHECK(!certainly(at(range<N>(19, 21)).defined));
}

TEST_CASE("phases: named in the order written, else the update's branches numbered") {
  const ParameterSet named = with_model(R"j({"name": "t", "update": "max(0, v - e * 3)",
    "phases": {"stopped": "v_next <= 0", "braking": "v_next < v"}})j");
  const Params<double> p = lift_params<double>(named);
  auto phase = [&](const Params<double>& q, const ParameterSet& ps, double v) {
    return phase_name(static_cast<unsigned>(evaluate(ModelId::custom, q, State<double>{v, 50, 0}, 0.1, 0.0).phases.first()), ps);
  };
  CHECK(phase(p, named, 0.1) == "stopped");
  CHECK(phase(p, named, 10) == "braking");
  const ParameterSet numbered = with_model(R"j({"name": "t", "update": "max(0, min(v + e * 2, (z - v) / 10))"})j");
  const Params<double> q = lift_params<double>(numbered);
  CHECK(phase(q, numbered, 0) == "branch-2");    // min(0.2, 5): v + e 2
  CHECK(phase(q, numbered, 45) == "branch-3");   // (50 - 45) / 10
  const auto m = numbered.custom();
  CHECK(m->phase_names == std::vector<std::string>{"branch-1", "branch-2", "branch-3"});
  // A min/max nest gives cases; each holds its own value where its conditions hold.
  CHECK(m->cases.size() == 3);
  const ParameterSet shape = with_model(R"j({"name": "t", "update": "v + e"})j");
  CHECK(shape.custom()->phase_names == std::vector<std::string>{"update"});
}

TEST_CASE("a model file is read relative to the spec and its errors name the file") {
  const std::string dir = std::string(CFCERT_SPECS_DIR);
  const Spec spec = read_spec_file(dir + "/acc-ctg.json");
  REQUIRE(spec.model == ModelId::custom);
  CHECK(std::string(model_info(spec.model, spec.parameters).name) == "acc-ctg");
  CHECK(spec.parameters.custom()->hash.size() == 64);
  CHECK_THROWS_AS(parse_spec(parse_exact_json(R"j({"model": "models/none.json"})j", dir + "/x.json")), InputError);
  try {
    parse_spec(parse_exact_json(R"j({"model": {"name": "m", "update": "v +"}})j", "s.json"));
    FAIL("no error");
  } catch (const InputError& e) {
    const std::string what = e.what();
    CHECK(what.find("s.json: /model/update, column 4: expected") == 0);
    CHECK(what.find("\n  v +\n     ^") != std::string::npos);
  }
}

TEST_CASE("exact enclosures of exp stay small: tiny values widen to 2^-4096, huge ones are refused") {
  const auto tiny = num::increasing(num::Increasing::exp, RationalInterval(*parse_rational("-1e60")));
  CHECK(tiny.lower() == Rational(0));
  Rational bound(1);
  mpq_div_2exp(bound.mpq(), bound.mpq(), 4096);
  CHECK(tiny.upper() == bound);
  CHECK(Rational(0) < tiny.upper());
  CHECK_THROWS_AS(num::increasing(num::Increasing::exp, RationalInterval(*parse_rational("1e60"))), std::domain_error);
  const auto t = num::increasing(num::Increasing::tanh, RationalInterval(*parse_rational("-1e-2000")));
  CHECK(!(Rational(0) < t.lower() - *parse_rational("-1e-2000")));  // lower end <= the value (tanh x < x < 0 here)
  CHECK(!(t.upper() < *parse_rational("-1e-2000")));
}

TEST_CASE_TEMPLATE("definedness is lazy: the branch not taken does not count", N, double, Interval, RationalInterval) {
  const ParameterSet ps = with_model(R"j({"name": "t", "update": "if(z > 7, v / (z - 7), 0) + if(z >= 7 or log(7 - z) > 0, 0, 1)"})j");
  const Params<N> p = lift_params<N>(ps);
  const N e = num::lift<N>(Rational(1, 10)), zero(0);
  auto at = [&](const N& z) { return evaluate(ModelId::custom, p, State<N>{N(5), z, zero}, e, zero); };
  CHECK(certainly(at(N(7)).defined));   // else branch; `or` decided by its first operand
  CHECK(certainly(at(N(8)).defined));
  CHECK(certainly(at(N(3)).defined));   // log(4) > 0
  if constexpr (!std::is_same_v<N, double>) {
    // z in [6, 8]: the condition is undecided and the other if's log may
    // take a number <= 0.
    const Update<N> u = at(range<N>(6, 8));
    CHECK(!certainly(u.defined));
    CHECK(!certainly_not(u.defined));
  }
  const ParameterSet guard = with_model(R"j({"name": "t", "update": "if(z >= 7, v + 0 * sqrt(z - 7), -1)"})j");
  const Params<N> q = lift_params<N>(guard);
  const Update<N> u = evaluate(ModelId::custom, q, State<N>{N(5), N(2), zero}, e, zero);
  CHECK(certainly(u.defined));
  CHECK(num::upper(u.v_next) == -1);
}

TEST_CASE("nesting counts parentheses, calls and unary operators, not grammar levels") {
  CustomModelSource s;
  s.name = "m";
  s.update = std::string(90, '(') + "v" + std::string(90, ')');
  CHECK_NOTHROW(compile_custom_model(s));
  s.update = "max(0, max(0, max(0, max(0, max(0, max(0, max(0, max(0, max(0, max(0, max(0, max(0, max(0, v)))))))))))))";
  CHECK_NOTHROW(compile_custom_model(s));
  s.update = std::string(120, '(') + "v" + std::string(120, ')');
  CHECK(compile_error(s).expected().find("nested at most 100") != std::string::npos);
}

TEST_CASE("on doubles the tape gives the evaluator's update bit for bit: value, definedness and phases") {
  std::vector<std::string> models;
  for (const auto& m : model_table()) models.push_back(builtin_formula(m.id));
  const char* extra[] = {
      // if, and, or, v_next in phases, a let the update does not use (lazy stretch)
      R"j({"name": "t1", "let": {"gap": "z - zeta", "unused": "1 / (z - 10)", "c": "sqrt(max(0, gap)) / tau"},
           "update": "max(0, if(gap > 0 and v < mu, min(v + e * alpha, c, mu), v - e * beta))",
           "phases": {"stopped": "v_next <= 0", "free": "gap > 0 and v < mu or not (v_next > c)"}})j",
      // exp, log, tanh, abs, a negative power, min of three, an input with its own range
      R"j({"name": "t2", "parameters": {"k": {"default": 0.5}}, "inputs": {"w": {"min": -1, "max": 3}},
           "let": {"r": "log(z - zeta_min) + exp(-abs(v - v_L) / mu) + tanh(k * (z - zeta))"},
           "update": "min(v + e * r, v + (z - 3)^-2, mu) - w * e * sigma"})j",
      // a domain of parameters alone, and one of state
      R"j({"name": "t3", "defined_when": "mu > 0", "update": "v + e * alpha * (1 - v / mu)"})j",
      R"j({"name": "t4", "defined_when": "z > zeta_min and v >= 0", "let": {"s": "(z - zeta_min) / (v + 1)"},
           "update": "if(s > tau, v + e, v - e * s)"})j",
      // a division by the state and a sqrt of a parameter's expression
      R"j({"name": "t5", "update": "v + e * sqrt(alpha * beta - 1) * (v_L - v) / (z - zeta)"})j",
  };
  for (const char* t : extra) models.push_back(t);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> speed(-2, 35), gap(-5, 60), unit(0, 1);
  for (const auto& text : models) {
    ParameterSet ps = with_model(text);
    const Params<double> p = lift_params<double>(ps);
    Params<double> other = p;  // alternating: the tape's cache of parameter results must follow
    other.alpha *= 1.5, other.tau *= 0.5;
    CAPTURE(ps.custom()->source.name);
    for (int i = 0; i < 2000; ++i) {
      const Params<double>& q = i % 3 == 0 ? other : p;
      // Some points on the edges: z at zeta, zeta_min, 3, 10; v at 0.
      double z = gap(rng), v = speed(rng);
      if (i % 7 == 0) z = std::vector<double>{7, 5, 3, 10}[static_cast<std::size_t>(i / 7) % 4];
      if (i % 11 == 0) v = 0;
      const State<double> s{v, z, speed(rng)};
      const double e = 0.1, d = unit(rng);
      const Update<double> tape = custom_update(q, s, e, d);
      const Update<double> evaluated = custom_update_evaluated(q, s, e, d);
      REQUIRE(certainly(tape.defined) == certainly(evaluated.defined));
      if (!certainly(tape.defined)) continue;
      REQUIRE(tape.v_next == evaluated.v_next);
      REQUIRE(tape.phases.bits() == evaluated.phases.bits());
    }
  }
}

TEST_CASE_TEMPLATE("a division counts as defined where its divisor reaches 0 only in a branch kept off that 0", N, Interval,
                   RationalInterval) {
  const N e = num::lift<N>(Rational(1, 10)), zero(0);
  const auto defined = [&](const std::string& update, const N& z) {
    const ParameterSet ps = with_model(R"j({"name": "t", "let": {"gap": "z - 7"}, "update": ")j" + update + R"j("})j");
    const Params<N> p = lift_params<N>(ps);
    return evaluate(ModelId::custom, p, State<N>{N(5), z, zero}, e, zero).defined;
  };
  // Intervals reach the divisor's 0 at their edge or inside; the branch is
  // taken only where it is not 0, so every point of the box is defined.
  // (Exact enclosures cannot hold the unbounded quotient there: points only.)
  std::vector<N> boxes = {N(7), N(8)};
  if constexpr (std::is_same_v<N, Interval>) boxes = {range<N>(7, 8), range<N>(6, 8), N(7)};
  for (const N& z : boxes) {
    CHECK(certainly(defined("if(gap <= 0, 0, v / gap)", z)));
    CHECK(certainly(defined("if(gap > 0, v / gap, 0)", z)));
    CHECK(certainly(defined("if(z > 7, v / (z - 7), 0)", z)));          // z > 7 for z - 7
    CHECK(certainly(defined("if(not (gap >= 0) or gap > 0, v / gap, 0)", z)));
    CHECK(certainly(defined("if(gap < 0 or (gap > 0 and v > 1), v / gap, 0)", z)));
  }
  // Branches that can be taken at gap = 0, or do not name the divisor.
  for (const std::string& update : {std::string("if(gap < 0, 0, v / gap)"), std::string("if(gap >= 0, v / gap, 0)"),
                                    std::string("if(gap > 0 or v > 1, v / gap, 0)"), std::string("if(z > 6, v / gap, 0)"),
                                    std::string("if(gap > 0, 0, v / gap)")}) {
    INFO(update);
    CHECK(!certainly(defined(update, range<N>(6, 8))));
    CHECK(certainly_not(defined(update, N(7))));
  }
  // A definition used both in a kept branch and outside it is not kept.
  CHECK(!certainly(defined("if(gap > 0, v / gap, 0) + 0 * (v / gap)", range<N>(6, 8))));
}

TEST_CASE("floor: exact on every number type, no slope across a step, folded on constants") {
  CHECK(num::floor(2.5) == 2);
  CHECK(num::floor(-0.5) == -1);
  const Interval i = num::floor(Interval(-0.5, 2.5));
  CHECK(i.inf() == -1);
  CHECK(i.sup() == 2);
  const RationalInterval q = num::floor(RationalInterval(Rational(7, 3), Rational(10, 3)));
  CHECK(q.lower() == Rational(2));
  CHECK(q.upper() == Rational(3));
  CHECK(floor_of(Rational(-7, 2)) == Rational(-4));
  CHECK(floor_of(*parse_rational("1e40")) == *parse_rational("1e40"));
  const Grad<Interval> flat = num::floor(Grad<Interval>::variable(Interval(2.1, 2.9), 0, 1));
  CHECK(flat.v.inf() == 2);
  CHECK(num::approx(flat.partial(0)) == 0);
  CHECK_THROWS_AS(num::floor(Grad<Interval>::variable(Interval(1.9, 2.1), 0, 1)), std::domain_error);
  sym::Program program;
  sym::ScopedProgram scope(program);
  const sym::Expr folded = num::floor(sym::Expr::constant(Rational(-7, 2)));
  REQUIRE(program.node(folded.id).op == sym::Op::constant);
  CHECK(program.node(folded.id).value == Rational(-4));
  // In a formula: whole braking steps from v = 10 m/s at beta per 1 s step.
  const ParameterSet ps = with_model(R"j({"name": "t", "update": "floor(v / (e * beta))"})j");
  const Params<RationalInterval> p = lift_params<RationalInterval>(ps);
  const auto u = evaluate(ModelId::custom, p, State<RationalInterval>{RationalInterval(10), RationalInterval(50), RationalInterval(0)},
                          RationalInterval(1), RationalInterval(0));
  CHECK(u.v_next.lower() == Rational(5));  // 10 / 1.67 = 5.99 (the paper's beta)
  CHECK(u.v_next.upper() == Rational(5));
}

TEST_CASE("a formula's min under a safe speed sqrt(A) - K gives the branch with its squared condition, as the built-in Gipps does") {
  const ParameterSet custom = with_model(builtin_formula(ModelId::gipps));
  const ParameterSet built;
  const Params<RationalInterval> pc = lift_params<RationalInterval>(custom), pb = lift_params<RationalInterval>(built);
  const RationalInterval e(Rational(1, 1000));
  // Far behind at low speed (accel is the value) and close at speed (safe is).
  for (const auto& [v, z] : {std::pair{Rational(5), Rational(300)}, std::pair{Rational(30), Rational(20)}}) {
    const State<RationalInterval> s{RationalInterval(v), RationalInterval(z), RationalInterval(0)};
    const Update<RationalInterval> a = evaluate(ModelId::gipps, pb, s, e, RationalInterval(0));
    const Update<RationalInterval> b = evaluate(ModelId::custom, pc, s, e, RationalInterval(0));
    REQUIRE(a.cases.size() == 3);
    REQUIRE(b.cases.size() == 3);
    for (std::size_t k = 0; k < 3; ++k) {
      CAPTURE(k);
      REQUIRE(a.cases[k].when.size() == b.cases[k].when.size());
      // The same branch holds at the state in both, with the same value.
      bool holds_a = true, holds_b = true;
      for (const auto& [l, r] : a.cases[k].when) holds_a = holds_a && certainly(l >= r);
      for (const auto& [l, r] : b.cases[k].when) holds_b = holds_b && certainly(l >= r);
      CHECK(holds_a == holds_b);
      if (holds_a) {
        CHECK(num::lower(a.cases[k].value) <= num::upper(b.cases[k].value));
        CHECK(num::lower(b.cases[k].value) <= num::upper(a.cases[k].value));
        CHECK(num::lower(a.v_next) <= num::upper(a.cases[k].value));
        CHECK(num::lower(a.cases[k].value) <= num::upper(a.v_next));
      }
    }
  }
}
