// The symbolic form: hash-consing, the rewrites that let bounds cancel,
// and evaluation on intervals, exact gradients and points.
#include <doctest/doctest.h>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"

using namespace cfcert;
using sym::Expr;

TEST_CASE("the same expression built twice is one node") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  const Expr v = Expr::variable(0), e = Expr::variable(1);
  const Expr a = v + e * (Expr(1) - v / Expr::constant(Rational(30)));
  const Expr b = v + e * (Expr(1) - v / Expr::constant(Rational(30)));
  CHECK(a.id == b.id);
  CHECK((a - b).id == Expr::constant(Rational(0)).id);
  CHECK(num::min(a, v).id == num::min(v, a).id);
}

TEST_CASE("a bound minus the min it takes part in is max(0, ...)") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  const Expr x = Expr::variable(0), y = Expr::variable(1);
  const Expr m = num::min(x, y);
  const Expr g = x - m;  // max(0, x - y): never negative
  const auto& node = p.node(g.id);
  CHECK(node.op == sym::Op::max);
  sym::Evaluator<Interval> ev(p);
  std::vector<Interval> values;
  REQUIRE(ev.run({Interval(-1, 1), Interval(-1, 1)}, values) == sym::EvalStatus::ok);
  CHECK(values[static_cast<std::size_t>(g.id)].inf() >= 0);
  // Plain interval arithmetic on x - min(x, y) would give [-2, 2].
  CHECK(((x + y) - x).id == y.id);
  CHECK(((x + y) - (x - Expr::constant(Rational(3)))).id == (y + Expr::constant(Rational(3))).id);
}

TEST_CASE("exact gradients: partial derivatives and the hull at a kink") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  const Expr z = Expr::variable(0), e = Expr::variable(1);
  const Expr tau = Expr::constant(Rational(8, 5));
  // Newell's z(t+e) - zeta = z - e min(30, (z - 7)/tau) - 7.
  const Expr g = z - e * num::min(Expr::constant(Rational(30)), (z - Expr::constant(Rational(7))) / tau) -
                 Expr::constant(Rational(7));
  sym::Evaluator<Grad<RationalInterval>> ev(p);
  std::vector<Grad<RationalInterval>> values;
  const std::vector<Grad<RationalInterval>> x = {
      Grad<RationalInterval>::variable(RationalInterval(Rational(7), Rational(20)), 0, 2),
      Grad<RationalInterval>::variable(RationalInterval(Rational(0), Rational(8, 5)), 1, 2)};
  REQUIRE(ev.run(x, values) == sym::EvalStatus::ok);
  const auto& r = values[static_cast<std::size_t>(g.id)];
  // d/dz = 1 - e/tau in [0, 1] exactly: monotone, the tangent at e = tau included.
  CHECK(r.partial(0).lower() == Rational(0));
  CHECK(r.partial(0).upper() == Rational(1));
  // d/de = -(z - 7)/tau <= 0.
  CHECK(r.partial(1).upper() == Rational(0));
}

TEST_CASE("evaluation reports square roots of negative and straddling arguments") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  const Expr x = Expr::variable(0);
  const auto root = num::sqrt_checked(x);
  CHECK_FALSE(root.defined.is_certain());
  sym::Evaluator<Interval> ev(p);
  std::vector<Interval> values;
  CHECK(ev.run({Interval(-2, -1)}, values) == sym::EvalStatus::failed);
  CHECK(ev.run({Interval(-1, 4)}, values) == sym::EvalStatus::partial);
  CHECK(values[static_cast<std::size_t>(root.root.id)].sup() >= 2);
  CHECK(ev.run({Interval(1, 4)}, values) == sym::EvalStatus::ok);
}

TEST_CASE("building an Expr without a program is a logic error") {
  CHECK_THROWS_AS(Expr::variable(0), std::logic_error);
}

TEST_CASE("a margin minus a premise's margin on the same quantity cancels it") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  const Expr x = num::sqrt_checked(Expr::variable(0)).root - Expr::constant(Rational(2)), v = Expr::variable(1);
  const Expr eb = Expr::constant(Rational(1, 600));
  // (x - (v - e beta)) - (x - v) = v - (v - e beta) = e beta
  CHECK(((x - (v - eb)) - (x - v)).id == eb.id);
}

TEST_CASE("expanded differences: polynomial terms cancel, others are left alone") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  const Expr v = Expr::variable(0), c = Expr::variable(1), e = Expr::variable(2);
  const Expr b = Expr::constant(Rational(19, 2));
  const Expr braked = v - e * b;
  // The braking envelope one step on: (c - e v') - v'^2/(2b) minus c - v^2/(2b) is e^2 b/2.
  const Expr next = (c - e * braked) - num::square(braked) / (Expr(2) * b);
  const Expr now = c - num::square(v) / (Expr(2) * b);
  const int d = p.expanded_sub(next.id, now.id);
  sym::Evaluator<RationalInterval> ev(p);
  std::vector<RationalInterval> values;
  for (int k = 0; k < 5; ++k) {
    const Rational vv(k * 7), cc(k * 3 + 1), ee(1, 1000 + k);
    REQUIRE(ev.run({vv, cc, ee}, values) == sym::EvalStatus::ok);
    CHECK(values[static_cast<std::size_t>(d)].lower() == ee * ee * Rational(19, 2) / Rational(2));
    CHECK(values[static_cast<std::size_t>(d)].is_point());
  }
  CHECK(p.node(d).op != sym::Op::sub);  // rebuilt as a sum of monomials
  // Not polynomial (a square root), or nothing cancels: plain sub.
  const Expr r = num::sqrt_checked(v).root;
  CHECK(p.expanded_sub(r.id, c.id) == (r - c).id);
  CHECK(p.expanded_sub(v.id, c.id) == (v - c).id);
}

TEST_CASE("expanded_sub squares a root away: Gipps's safe speed against its own level set") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  using sym::Expr;
  const Expr v = Expr::variable(0), c = Expr::variable(1);
  const Rational beta(167, 100), t1(2, 3), tr(1);
  const Expr b = Expr::constant(beta), bt = Expr::constant(beta * t1);
  // safe = sqrt((beta tau_1)^2 + 2 beta c + 2 beta (tau_1 - tau') v) - beta tau_1, and
  // c - tau_1 safe - safe^2/(2 beta) is (tau' - tau_1) v wherever the root is defined.
  const Expr arg = num::square(bt) + Expr(2) * b * c + Expr(2) * b * Expr::constant(t1 - tr) * v;
  const Expr safe = num::sqrt_checked(arg).root - bt;
  const Expr margin = c - Expr::constant(t1) * safe - num::square(safe) / (Expr(2) * b);
  const int d = p.expanded_sub(c.id, (c - margin).id);
  sym::Evaluator<RationalInterval> ev(p);
  std::vector<RationalInterval> values;
  for (int k = 0; k < 6; ++k) {
    const Rational vv(k * 5, 3), cc(k * k + 2);
    REQUIRE(ev.run({vv, cc}, values) == sym::EvalStatus::ok);
    CHECK(values[static_cast<std::size_t>(d)].is_point());
    CHECK(values[static_cast<std::size_t>(d)].lower() == (tr - t1) * vv);
  }
}

TEST_CASE("expanded_sub: a root cubed is the argument times the root") {
  sym::Program p;
  sym::ScopedProgram scope(p);
  using sym::Expr;
  const Expr x = Expr::variable(0);
  const Expr r = num::sqrt_checked(x).root;
  const int cube = p.expanded_sub((r * r * r).id, (x * r).id);
  CHECK(p.node(cube).op == sym::Op::constant);
  CHECK(p.node(cube).value == Rational(0));
  // sqrt(x)^2 - x is 0; sqrt(x)^2 - sqrt(x) is x - sqrt(x), nothing cancelled.
  const int square = p.expanded_sub((r * r).id, x.id);
  CHECK(p.node(square).op == sym::Op::constant);
  CHECK(p.node(square).value == Rational(0));
  CHECK(p.expanded_sub((r * r).id, r.id) == (r * r - r).id);
}
