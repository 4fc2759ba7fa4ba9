// libFuzzer target: a custom model's update formula. Parsing either gives a
// model or a CustomModelError (never another exception); a model then runs
// on doubles, intervals, exact enclosures and symbols without a crash, and
// an exact point value lies inside the interval enclosure of the same state.
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <string>

#include "cfcert/model/models.hpp"
#include "cfcert/number/expr_eval.hpp"

using namespace cfcert;

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 4096) return 0;
  const std::string text(reinterpret_cast<const char*>(data), size);
  CustomModelSource src;
  src.name = "fuzz";
  src.parameters = {{"k", "1", "", Rational(1, 3), std::nullopt, std::nullopt}};
  src.lets = {{"g", "z - zeta"}};
  src.input = CustomInput{"eta", Rational(0), Rational(1)};
  src.update = text;
  std::shared_ptr<CustomModel> m;
  try {
    m = compile_custom_model(src);
  } catch (const CustomModelError&) {
    return 0;
  }
  ParameterSet ps;
  ps.set_custom(m, {Rational(1, 3)});
  const Params<double> pd = lift_params<double>(ps);
  const Params<Interval> pi = lift_params<Interval>(ps);
  const Params<RationalInterval> pr = lift_params<RationalInterval>(ps);
  for (const auto& [v, z] : {std::pair<int, int>{0, 0}, {10, 30}, {-3, 7}, {25, 5}}) {
    const Update<double> ud = evaluate(ModelId::custom, pd, State<double>{double(v), double(z), 5.0}, 0.1, 0.5);
    const Update<Interval> ui = evaluate(ModelId::custom, pi, State<Interval>{Interval(v), Interval(z), Interval(5)},
                                         num::lift<Interval>(Rational(1, 10)), Interval(0.5));
    const Update<RationalInterval> ur =
        evaluate(ModelId::custom, pr, State<RationalInterval>{RationalInterval(Rational(v)), RationalInterval(Rational(z)), RationalInterval(Rational(5))},
                 RationalInterval(Rational(1, 10)), RationalInterval(Rational(1, 2)));
    (void)ud;
    // Both defined: the exact enclosure and the interval one meet.
    if (certainly(ui.defined) && certainly(ur.defined) && std::isfinite(ui.v_next.inf()) && std::isfinite(ui.v_next.sup()) &&
        (num::upper(ur.v_next) < ui.v_next.inf() || ui.v_next.sup() < num::lower(ur.v_next)))
      std::abort();
    // Certainly undefined in one, certainly defined in the other: a contradiction.
    if ((certainly(ui.defined) && certainly_not(ur.defined)) || (certainly_not(ui.defined) && certainly(ur.defined))) std::abort();
  }
  sym::Program program;
  sym::ScopedProgram scope(program);
  const Params<sym::Expr> pe = lift_params<sym::Expr>(ps);
  evaluate(ModelId::custom, pe, State<sym::Expr>{sym::Expr::variable(0), sym::Expr::variable(1), sym::Expr::variable(2)},
           sym::Expr::variable(3), sym::Expr::variable(4));
  const sym::Evaluator<Interval> ev(program);
  std::vector<Interval> values;
  ev.run({Interval(0, 30), Interval(0, 100), Interval(0, 30), Interval(0.1), Interval(0, 1)}, values);
  const sym::Evaluator<Grad<RationalInterval>> gv(program);
  std::vector<Grad<RationalInterval>> g;
  std::vector<Grad<RationalInterval>> x;
  for (int i = 0; i < 5; ++i) x.push_back(Grad<RationalInterval>::variable(RationalInterval(Rational(i), Rational(i + 1)), static_cast<std::size_t>(i), 5));
  gv.run(x, g);
  return 0;
}
