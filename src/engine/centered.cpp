#include "cfcert/engine/centered.hpp"

#include <algorithm>
#include <stdexcept>

#include "cfcert/number/expr.hpp"
#include "cfcert/number/expr_eval.hpp"

namespace cfcert {

struct CenteredMargins::Impl {
  sym::Program program;
  std::vector<int> margin;   // node per obligation (-1: definedness)
  std::vector<char> strict;  // per obligation
  std::unique_ptr<sym::Evaluator<Interval>> at_centre;
  std::unique_ptr<sym::Evaluator<Grad<Interval>>> slopes;
};

CenteredMargins::CenteredMargins(const CertifyProblem& pr) : impl_(std::make_unique<Impl>()) {
  if (pr.question != Question::principle) throw std::invalid_argument("centred margins answer a principle question");
  {
    sym::ScopedProgram scope(impl_->program);
    using sym::Expr;
    std::vector<Expr> x;
    for (int i = 0; i < var_count; ++i) x.push_back(Expr::variable(i));
    const Params<Expr> p = problem::params_at(pr, x);
    const problem::Built<Expr> b = problem::build(pr, p, x);
    for (const auto& o : obligations(pr.principle, p, b.t, pr.options)) {
      impl_->margin.push_back(o.definedness ? -1 : o.conclusion.margin().id);
      impl_->strict.push_back(o.conclusion.strict ? 1 : 0);
    }
  }
  impl_->at_centre = std::make_unique<sym::Evaluator<Interval>>(impl_->program);
  impl_->slopes = std::make_unique<sym::Evaluator<Grad<Interval>>>(impl_->program);
}

CenteredMargins::~CenteredMargins() = default;

bool CenteredMargins::holds(std::size_t k, const std::vector<Interval>& x) const {
  if (k >= impl_->margin.size() || impl_->margin[k] < 0) return false;
  const std::size_t node = static_cast<std::size_t>(impl_->margin[k]);
  constexpr int v = static_cast<int>(Var::v), z = static_cast<int>(Var::z);
  // Per thread, reused: a trace asks this at every step.
  thread_local std::vector<Grad<Interval>> over, g;
  thread_local std::vector<Interval> centre, f;
  over.resize(var_count);
  centre.assign(x.begin(), x.end());
  centre.resize(var_count, Interval(0));
  for (int i = 0; i < var_count; ++i) over[static_cast<std::size_t>(i)] = Grad<Interval>::constant(centre[static_cast<std::size_t>(i)]);
  over[v] = Grad<Interval>::variable(centre[v], 0, 2);
  over[z] = Grad<Interval>::variable(centre[z], 1, 2);
  double c[2];
  for (int j : {0, 1}) {
    const Interval& r = centre[j == 0 ? v : z];
    c[j] = std::clamp(0.5 * r.inf() + 0.5 * r.sup(), r.inf(), r.sup());
  }
  const Interval box_v = centre[v], box_z = centre[z];
  centre[v] = Interval(c[0]);
  centre[z] = Interval(c[1]);
  if (impl_->slopes->run(over, g) != sym::EvalStatus::ok || impl_->at_centre->run(centre, f) != sym::EvalStatus::ok)
    return false;
  const Interval m = f[node] + g[node].partial(0) * (box_v - Interval(c[0])) + g[node].partial(1) * (box_z - Interval(c[1]));
  return impl_->strict[k] ? m.inf() > 0 : m.inf() >= 0;
}

}  // namespace cfcert
