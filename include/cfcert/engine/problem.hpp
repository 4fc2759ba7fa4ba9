#pragma once
// The statement of a one-step question, in any number type: the
// transition from the free variables, the obligations of the problem
// (its principle's, or its invariant question's) and their premises.
// Shared by the search (engine/certify.cpp) and the certificate checker
// (check/checker.cpp), which must agree on what is proved, not on how.
#include <stdexcept>
#include <vector>

#include "cfcert/engine/certify.hpp"
#include "cfcert/model/gipps.hpp"
#include "cfcert/number/expr.hpp"

namespace cfcert::problem {

constexpr int vi(Var x) { return static_cast<int>(x); }

template <class N> struct Built {
  Transition<N> t;
  Tri defined{true};
  DomainIssue issue = DomainIssue::none;
  std::vector<Condition<N>> leader_conditions;
  std::vector<UpdateCase<N>> cases;  // of the first step's update
};

template <class N>
N leader_next(const LeaderAssumption& l, const N& v_leader, const N& e, const N& free_value,
              std::vector<Condition<N>>& conditions) {
  switch (l.kind) {
    case LeaderClass::stationary: return N(0);
    case LeaderClass::constant: return v_leader;
    case LeaderClass::braking: return num::max(N(0), v_leader - e * num::lift<N>(l.decel));
    case LeaderClass::bounded:
      if (l.max_accel) conditions.push_back({e * num::lift<N>(*l.max_accel), free_value - v_leader});
      if (l.max_decel) conditions.push_back({free_value - v_leader + e * num::lift<N>(*l.max_decel), N(0)});
      return free_value;
  }
  return N(0);
}

template <class N>
Built<N> build(const CertifyProblem& pr, const Params<N>& p, const std::vector<N>& x) {
  Built<N> b;
  const N& e = x[vi(Var::e)];
  const N v_leader = pr.leader.kind == LeaderClass::stationary ? N(0) : x[vi(Var::v_leader)];
  const N z = pr.equilibrium_line
                  ? num::lift<N>(pr.parameters[ParameterId::zeta]) + num::lift<N>(pr.parameters[ParameterId::tau]) * x[vi(Var::v)]
                  : x[vi(Var::z)];
  const State<N> now{x[vi(Var::v)], z, v_leader};
  const N vl1 = leader_next(pr.leader, v_leader, e, x[vi(Var::v_leader_next)], b.leader_conditions);
  const Update<N> u1 = evaluate(pr.model, p, now, e, x[vi(Var::dawdle)]);
  b.t = Transition<N>{now, e, u1.v_next, vl1};
  b.defined = u1.defined;
  b.issue = u1.issue;
  b.cases = u1.cases;
  if (is_two_step(pr.principle) && !certainly_not(u1.defined)) {
    const State<N> next = b.t.next_state();
    const N vl2 = leader_next(pr.leader, vl1, e, x[vi(Var::v_leader_next2)], b.leader_conditions);
    const Update<N> u2 = evaluate(pr.model, p, next, e, x[vi(Var::dawdle2)]);
    b.t.v_next2 = u2.v_next;
    b.t.v_leader_next2 = vl2;
    b.defined = b.defined & u2.defined;
    if (b.issue == DomainIssue::none) b.issue = u2.issue;
  }
  return b;
}

template <class N> Condition<N> template_condition(const Template& t, const Params<N>& p, const State<N>& s) {
  const N c = principle_detail::clearance(p, s);
  switch (t.kind) {
    case Template::time_gap: return {c, p.tau * s.v};
    case Template::stopping_distance: return {c, principle_detail::stopping_distance(p, s.v)};
    case Template::braking_envelope: return {c, num::square(s.v) / (N(2) * num::lift<N>(t.b))};
  }
  return {c, c};
}

// The obligations of a problem: its principle's, or its question's.
template <class N>
std::vector<Obligation<N>> problem_obligations(const CertifyProblem& pr, const Params<N>& p, const Built<N>& b) {
  if (pr.question == Question::principle) return obligations(pr.principle, p, b.t, pr.options);
  std::vector<Obligation<N>> out;
  const State<N> at = pr.question == Question::initial ? b.t.now : b.t.next_state();
  // For all time every state reached must be defined, not only where the
  // one-step engine looks: I is inductive only if the update is defined on
  // all of it (docs/all-time.md).
  if (pr.question == Question::invariance)
    out.push_back({"defined", "the update is defined at every state of the invariant", {}, true, {}});
  for (PrincipleId id : pr.premises)
    if (auto c = premise_condition(id, p, at)) out.push_back({principle_info(id).name, principle_info(id).premise_form, {}, false, *c});
  static const char* template_names[] = {"template-1", "template-2", "template-3", "template-4"};
  if (pr.templates.size() > 4) throw std::invalid_argument("at most 4 templates");
  // For the inductive question a template is quadratic in v(t+e): where the
  // model gives its branches, the template is proved branch by branch, each
  // where its branch is the update.
  static const char* case_names[4][6] = {
      {"template-1 [case 1]", "template-1 [case 2]", "template-1 [case 3]", "template-1 [case 4]", "template-1 [case 5]", "template-1 [case 6]"},
      {"template-2 [case 1]", "template-2 [case 2]", "template-2 [case 3]", "template-2 [case 4]", "template-2 [case 5]", "template-2 [case 6]"},
      {"template-3 [case 1]", "template-3 [case 2]", "template-3 [case 3]", "template-3 [case 4]", "template-3 [case 5]", "template-3 [case 6]"},
      {"template-4 [case 1]", "template-4 [case 2]", "template-4 [case 3]", "template-4 [case 4]", "template-4 [case 5]", "template-4 [case 6]"}};
  const bool by_case = pr.question == Question::invariance && !b.cases.empty() && b.cases.size() <= 6 &&
                       !is_two_step(pr.principle);
  for (std::size_t i = 0; i < pr.templates.size(); ++i) {
    if (!by_case) {
      out.push_back({template_names[i], "the invariant's template", {}, false, template_condition(pr.templates[i], p, at)});
      continue;
    }
    for (std::size_t k = 0; k < b.cases.size(); ++k) {
      Transition<N> t = b.t;
      t.v_next = b.cases[k].value;
      std::vector<Condition<N>> when;
      for (const auto& [lhs, rhs] : b.cases[k].when) when.push_back({lhs, rhs});
      out.push_back({case_names[i][k], "the invariant's template, where v(t+e) is this branch of the update", when,
                     false, template_condition(pr.templates[i], p, t.next_state())});
    }
  }
  if (pr.question == Question::initial && !pr.initial_premises.empty()) {
    // The initial set is the states where these hold: each conclusion is
    // proved under them.
    std::vector<Condition<N>> assumed;
    for (PrincipleId id : pr.initial_premises)
      if (auto c = premise_condition(id, p, b.t.now)) assumed.push_back(*c);
    for (auto& o : out) o.premises.insert(o.premises.end(), assumed.begin(), assumed.end());
  }
  if (pr.question == Question::invariance) {
    const Box& d = pr.domain;
    auto bound = [&](const char* name, const char* formula, const N& value, Var x, bool upper) {
      const N edge = num::lift<N>(upper ? d[vi(x)].hi : d[vi(x)].lo);
      out.push_back({name, formula, {}, false, upper ? Condition<N>{edge, value} : Condition<N>{value, edge}});
    };
    bound("stays-v-min", "v(t+e) >= the domain's least v", at.v, Var::v, false);
    bound("stays-v-max", "v(t+e) <= the domain's largest v", at.v, Var::v, true);
    if (!pr.equilibrium_line) {
      bound("stays-z-min", "z(t+e) >= the domain's least z", at.z, Var::z, false);
      bound("stays-z-max", "z(t+e) <= the domain's largest z", at.z, Var::z, true);
    }
    if (pr.leader.kind != LeaderClass::stationary) {
      bound("stays-v_leader-min", "v_L(t+e) >= the domain's least v_L", at.v_leader, Var::v_leader, false);
      bound("stays-v_leader-max", "v_L(t+e) <= the domain's largest v_L", at.v_leader, Var::v_leader, true);
    }
  }
  return out;
}

// clearance >= v tau' + v^2/(2 beta), solved for v: v <= -beta tau' +
// sqrt(beta^2 tau'^2 + 2 beta (z - zeta) + v_L^2). Implied by the premise
// (the argument is then >= (v + beta tau')^2 >= 0), so adding it leaves the
// premises' set unchanged; written as the simplified Gipps model writes its
// safe speed, so that its difference with the model's branch cancels.
template <class N> Condition<N> stopping_distance_speed_form(const Params<N>& p, const State<N>& s) {
  return {models::gipps_safe_speed(p, s, p.tau_reaction).root, s.v};
}

template <class N> std::vector<Condition<N>> premise_conditions(const CertifyProblem& pr, const Params<N>& p,
                                                                const Built<N>& b, const Obligation<N>& o) {
  std::vector<Condition<N>> out;
  if (pr.question == Question::initial) return o.premises;  // the premises are what is checked
  const bool solved_form = pr.model == ModelId::gipps_simplified;
  for (PrincipleId id : pr.premises)
    if (auto c = premise_condition(id, p, b.t.now)) {
      out.push_back(*c);
      if (solved_form && id == PrincipleId::safe_stopping_distance) out.push_back(stopping_distance_speed_form(p, b.t.now));
    }
  for (const auto& c : o.premises) out.push_back(c);
  for (const auto& c : b.leader_conditions) out.push_back(c);
  if (pr.question != Question::initial)
    for (const Template& t : pr.templates) {
      out.push_back(template_condition(t, p, b.t.now));
      if (solved_form && t.kind == Template::stopping_distance) out.push_back(stopping_distance_speed_form(p, b.t.now));
    }
  return out;
}

// Is the update defined at every state, every step e and every dawdling,
// whatever the leader does? True when running the model on symbols shows
// no domain condition and its expression takes square roots of positive
// constants only and divides by nonzero constants only (the Newell
// family: (z - zeta) / tau). Then well-definedness holds for all time from
// any initial set, however far the trajectories go (BDA-Newell's collision
// included). False is no claim: the model may still be defined where its
// trajectories go.
inline bool defined_everywhere(ModelId model, const ParameterSet& parameters) {
  sym::Program program;
  sym::ScopedProgram scope(program);
  using sym::Expr;
  const Params<Expr> p = lift_params<Expr>(parameters);
  const Update<Expr> u = evaluate(model, p, State<Expr>{Expr::variable(0), Expr::variable(1), Expr::variable(2)},
                                  Expr::variable(3), Expr::variable(4));
  if (!certainly(u.defined)) return false;
  for (std::size_t i = 0; i < program.size(); ++i) {
    const sym::Node& n = program.node(static_cast<int>(i));
    if (n.op != sym::Op::div && n.op != sym::Op::sqrt) continue;
    const sym::Node& arg = program.node(n.op == sym::Op::div ? n.args[1] : n.args[0]);
    if (arg.op != sym::Op::constant) return false;
    if (n.op == sym::Op::div ? arg.value == Rational(0) : !(Rational(0) < arg.value)) return false;
  }
  return true;
}

}  // namespace cfcert::problem
