#include "cfcert/statement/question.hpp"

#include <limits>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include <gmp.h>

namespace cfcert {

namespace {
constexpr int vi(Var x) { return static_cast<int>(x); }
}  // namespace

using problem::build;
using problem::problem_obligations;

const char* var_name(Var x) {
  static const char* names[] = {"v", "z", "v_leader", "v_leader_next", "v_leader_next2", "e", "dawdle", "dawdle2",
                                "parameter_1", "parameter_2", "parameter_3", "parameter_4"};
  return names[static_cast<int>(x)];
}
const char* var_unit(Var x) {
  static const char* units[] = {"m/s", "m", "m/s", "m/s", "m/s", "s", "1", "1", "1", "1", "1", "1"};
  return units[static_cast<int>(x)];
}
std::string variable_name(const CertifyProblem& p, int var) {
  if (var == vi(Var::z) && p.gap_from) return std::string("z_minus_") + parameter_info(*p.gap_from).name;
  const auto k = static_cast<std::size_t>(var - first_parameter_var);
  if (var >= first_parameter_var && k < p.ranged.size()) return parameter_info(p.ranged[k]).name;
  return var_name(static_cast<Var>(var));
}
Range parameter_range(const CertifyProblem& p, ParameterId id) {
  const auto it = std::find(p.ranged.begin(), p.ranged.end(), id);
  if (it == p.ranged.end()) return {p.parameters[id], p.parameters[id]};
  return p.domain[static_cast<std::size_t>(first_parameter_var) + static_cast<std::size_t>(it - p.ranged.begin())];
}

std::vector<ParameterRange> parameter_ranges(const CertifyProblem& p) {
  std::vector<ParameterRange> out;
  for (std::size_t k = 0; k < p.ranged.size(); ++k)
    out.push_back({p.ranged[k], p.domain[static_cast<std::size_t>(first_parameter_var) + k]});
  return out;
}

CertifyProblem at_parameter_point(const CertifyProblem& p, const std::vector<Rational>& values) {
  if (values.size() != p.ranged.size()) throw std::invalid_argument("a value per ranging parameter");
  CertifyProblem out = p;
  for (std::size_t k = 0; k < values.size(); ++k) out.parameters.set(p.ranged[k], values[k]);
  out.ranged.clear();
  for (std::size_t k = 0; k < max_ranged_parameters; ++k) out.domain[static_cast<std::size_t>(first_parameter_var) + k] = {Rational(0), Rational(0)};
  if (out.gap_from) {
    out.domain[vi(Var::z)] = p.z_range;
    out.gap_from.reset();
  }
  return out;
}

Rational spacing_at(const CertifyProblem& p, const Point& x) {
  if (!p.gap_from) return x[vi(Var::z)];
  const auto it = std::find(p.ranged.begin(), p.ranged.end(), *p.gap_from);
  const Rational jam = it == p.ranged.end() ? p.parameters[*p.gap_from]
                                            : x[static_cast<std::size_t>(first_parameter_var + (it - p.ranged.begin()))];
  return x[vi(Var::z)] + jam;
}
std::string variable_unit(const CertifyProblem& p, int var) {
  const auto k = static_cast<std::size_t>(var - first_parameter_var);
  if (var >= first_parameter_var && k < p.ranged.size()) return parameter_info(p.ranged[k]).unit;
  return var_unit(static_cast<Var>(var));
}
const char* to_string(LeaderClass c) {
  switch (c) {
    case LeaderClass::stationary: return "stationary";
    case LeaderClass::constant: return "constant";
    case LeaderClass::braking: return "braking";
    case LeaderClass::bounded: return "bounded";
  }
  return "?";
}
const char* to_string(Verdict v) {
  switch (v) {
    case Verdict::certified: return "certified";
    case Verdict::violated: return "violated";
    case Verdict::inconclusive: return "inconclusive";
  }
  return "?";
}

Interval enclosing_interval(const Range& r) {
  return Interval(enclosing_doubles(r.lo).first, enclosing_doubles(r.hi).second);
}

Unbounded either(const Unbounded& a, const Unbounded& b) {
  Unbounded out;
  for (std::size_t i = 0; i < static_cast<std::size_t>(var_count); ++i) {
    out.below[i] = a.below[i] || b.below[i];
    out.above[i] = a.above[i] || b.above[i];
  }
  return out;
}

void reopen_windows(Box& root, const Unbounded& u) {
  auto reach = [](const Rational& q) { return q < Rational(-1) ? -q : Rational(1) < q ? q : Rational(1); };
  for (std::size_t i = 0; i < static_cast<std::size_t>(var_count); ++i) {
    if (!(root[i].hi < root[i].lo)) continue;
    if (u.above[i]) root[i].hi = root[i].lo + reach(root[i].lo);
    else if (u.below[i]) root[i].lo = root[i].hi - reach(root[i].hi);
  }
}

bool within_domain(const CertifyProblem& p, Var x, const Range& inner) {
  const auto i = static_cast<std::size_t>(x);
  const Range& r = x == Var::z && p.gap_from ? p.z_range : p.domain[i];
  return (p.unbounded.below[i] || !(inner.lo < r.lo)) && (p.unbounded.above[i] || !(r.hi < inner.hi));
}

std::vector<Interval> extended_enclosure(const Box& box, const Box& root, const Unbounded& u, bool* extended) {
  std::vector<Interval> x;
  bool any = false;
  constexpr double infinity = std::numeric_limits<double>::infinity();
  for (int i = 0; i < var_count; ++i) {
    const auto k = static_cast<std::size_t>(i);
    Interval r = enclosing_interval(box[k]);
    const bool low = u.below[k] && box[k].lo == root[k].lo, high = u.above[k] && box[k].hi == root[k].hi;
    if (low || high) r = Interval(low ? -infinity : r.inf(), high ? infinity : r.sup()), any = true;
    x.push_back(r);
  }
  if (extended) *extended = any;
  return x;
}

std::string to_string(const Template& t) {
  switch (t.kind) {
    case Template::time_gap: return "clearance >= tau v";
    case Template::closing: return "clearance <= tau v";
    case Template::stopping_distance:
      if (t.reaction_of)
        return std::string("clearance >= v (") + (*t.reaction_of == ParameterId::tau_1 ? "tau_1" : "tau'") +
               " - e) + v^2/(2 beta)";
      return "clearance >= v tau' + v^2/(2 beta)";
    case Template::braking_envelope:
      return t.b_is_beta ? "clearance >= v^2/(2 beta)" : "clearance >= v^2/(2 b), b = " + to_exact_string(t.b) + " m/s^2";
    case Template::desired_gap: return "z - zeta' >= " + to_exact_string(t.k) + " s*(v)";
    case Template::energy:
      return "v^2/(2 alpha) + g + s0^2/g" +
             (t.tilt == Rational(0) ? std::string() : " - " + to_exact_string(t.tilt) + " v (g - s0)/(g + s0)") + " <= " +
             to_exact_string(t.level) + " m, g = z - zeta', s0 = zeta - zeta'";
  }
  return "?";
}

std::array<bool, var_count> free_variables(const CertifyProblem& p) {
  std::array<bool, var_count> f{};
  const bool two = is_two_step(p.principle);
  const bool moving = p.leader.kind != LeaderClass::stationary;
  f[static_cast<int>(Var::v)] = f[static_cast<int>(Var::z)] = f[static_cast<int>(Var::e)] = true;
  f[static_cast<int>(Var::v_leader)] = moving;
  f[static_cast<int>(Var::v_leader_next)] = p.leader.kind == LeaderClass::bounded;
  f[static_cast<int>(Var::v_leader_next2)] = two && p.leader.kind == LeaderClass::bounded;
  f[static_cast<int>(Var::dawdle)] = model_info(p.model, p.parameters).has_disturbance;
  f[static_cast<int>(Var::dawdle2)] = two && model_info(p.model, p.parameters).has_disturbance;
  if (p.equilibrium_line) f[static_cast<int>(Var::z)] = false;
  for (std::size_t k = 0; k < p.ranged.size() && k < max_ranged_parameters; ++k) f[static_cast<std::size_t>(first_parameter_var) + k] = true;
  if (p.question == Question::initial) {  // no step is taken
    f[static_cast<int>(Var::e)] = f[static_cast<int>(Var::v_leader_next)] = f[static_cast<int>(Var::dawdle)] = false;
    f[static_cast<int>(Var::v_leader_next2)] = f[static_cast<int>(Var::dawdle2)] = false;
  }
  return f;
}

std::vector<std::string> obligation_names(PrincipleId id) {
  sym::Program program;
  sym::ScopedProgram scope(program);
  using sym::Expr;
  ParameterSet defaults;
  const Params<Expr> p = lift_params<Expr>(defaults);
  Transition<Expr> t{State<Expr>{Expr::variable(0), Expr::variable(1), Expr::variable(2)}, Expr::variable(3),
                     Expr::variable(4), Expr::variable(5), Expr::variable(6), Expr::variable(7)};
  std::vector<std::string> names;
  for (const auto& o : obligations(id, p, t)) names.emplace_back(o.name);
  return names;
}

std::vector<std::string> obligation_names(const CertifyProblem& problem) {
  if (problem.question == Question::principle) return obligation_names(problem.principle);
  sym::Program program;
  sym::ScopedProgram scope(program);
  using sym::Expr;
  std::vector<Expr> x;
  for (int i = 0; i < var_count; ++i) x.push_back(Expr::variable(i));
  const Params<Expr> p = problem::params_at(problem, x);
  std::vector<std::string> names;
  for (const auto& o : problem_obligations(problem, p, build(problem, p, x))) names.emplace_back(o.name);
  return names;
}

const char* to_string(InitialKind k) {
  switch (k) {
    case InitialKind::box: return "box";
    case InitialKind::equilibrium: return "equilibrium";
    case InitialKind::premises: return "premises";
  }
  return "?";
}

const char* to_string(TraceArithmetic a) {
  switch (a) {
    case TraceArithmetic::interval: return "interval";
    case TraceArithmetic::qr: return "qr";
    case TraceArithmetic::exact: return "exact";
  }
  return "?";
}

std::string to_string(const Core& core) {
  return "the core " + to_string(core.level_set) + " (v in [" + to_exact_string(core.v.lo) + ", " + to_exact_string(core.v.hi) +
         "] m/s, z in [" + to_exact_string(core.z.lo) + ", " + to_exact_string(core.z.hi) + "] m)";
}

std::string core_box_holds_level_set(const CertifyProblem& problem, const Core& core, const std::vector<PrincipleId>& premises) {
  if (core.level_set.kind != Template::energy) return "a core's template is an energy level set";
  for (ParameterId id : {ParameterId::zeta, ParameterId::zeta_min})
    if (std::find(problem.ranged.begin(), problem.ranged.end(), id) != problem.ranged.end())
      return "a core needs zeta and zeta' to be one value each";
  if (problem.gap_from) return "a core needs z to be the spacing, not a gap";
  // Where z < zeta' the polynomial form of the level set is no energy: the
  // domain must not reach there (at z = zeta' the form fails, so such
  // states are outside the core, as they should be).
  const bool jam = std::find(premises.begin(), premises.end(), PrincipleId::minimum_jam_spacing) != premises.end();
  if (problem.unbounded.any() || (!jam && problem.domain[vi(Var::z)].lo < problem.parameters[ParameterId::zeta_min]))
    return "a core needs a bounded domain and z >= zeta' (the domain's, or the premise minimum-jam-spacing)";
  const Rational s0 = problem.parameters[ParameterId::zeta] - problem.parameters[ParameterId::zeta_min];
  const Rational& level = core.level_set.level;
  if (!(Rational(0) < s0)) return "a core needs zeta > zeta'";
  const Rational& tilt = core.level_set.tilt;
  const Rational alpha_hi = parameter_range(problem, ParameterId::alpha).hi;
  if (tilt < Rational(0) || !(Rational(0) < parameter_range(problem, ParameterId::alpha).lo))
    return "a core needs tilt >= 0 and alpha > 0";
  // With psi = (g - s0)/(g + s0) in (-1, 1) for g > 0, the energy is at
  // least g + s0^2/g - alpha tilt^2/2 (the least over v of v^2/(2 alpha) -
  // tilt v psi), and g + s0^2/g >= 2 s0: so the set's gaps are among the g
  // with g^2 - level' g + s0^2 <= 0, level' = level + alpha tilt^2/2, and it
  // is empty below level' = 2 s0.
  const Rational widened = level + alpha_hi * tilt * tilt / Rational(2);
  if (widened < Rational(2) * s0) return "";
  const Rational g_lo = core.z.lo - problem.parameters[ParameterId::zeta_min];
  const Rational g_hi = core.z.hi - problem.parameters[ParameterId::zeta_min];
  auto outside_roots = [&](const Rational& g) { return !(g * g - widened * g + s0 * s0 < Rational(0)); };
  if (!(Rational(0) < g_lo)) return "the core's box must keep z > zeta'";
  if (!(g_lo * Rational(2) <= widened && outside_roots(g_lo)) || !(widened <= g_hi * Rational(2) && outside_roots(g_hi)))
    return "the core's z range does not hold every gap of the level set";
  // v^2/(2 alpha) - tilt |v| <= level - 2 s0 on the set; at |v| = b >= alpha
  // tilt the left side grows with |v| and falls with alpha, so a bound b
  // with b^2 - 2 alpha_hi tilt b > 2 alpha_hi (level - 2 s0) holds every speed.
  for (const Rational& b : {core.v.hi, -core.v.lo})
    if (b < alpha_hi * tilt || !(Rational(2) * alpha_hi * (level - Rational(2) * s0) < b * b - Rational(2) * alpha_hi * tilt * b))
      return "the core's v range does not hold every speed of the level set";
  return "";
}

std::vector<InvariantQuestion> invariant_questions(const CertifyProblem& problem, const InitialSet& initial,
                                                   const std::vector<PrincipleId>& premises,
                                                   const std::vector<Template>& templates,
                                                   unsigned reached_after, const Unbounded& relaxed,
                                                   const std::optional<Core>& core) {
  std::vector<InvariantQuestion> out;
  if (core) {
    if (reached_after || relaxed.any() || initial.kind == InitialKind::premises)
      throw std::invalid_argument("an invariant with a core is entered at once, bounded, from a box or equilibrium initial set");
    const std::string why = core_box_holds_level_set(problem, *core, premises);
    if (!why.empty()) throw std::invalid_argument(why);
  }
  CertifyProblem base = problem;
  base.premises = premises;
  base.templates = templates;
  if (reached_after > 1) throw std::invalid_argument("an invariant is entered at once or after one step");
  for (int i = 0; i < var_count; ++i)
    if ((relaxed.below[static_cast<std::size_t>(i)] || relaxed.above[static_cast<std::size_t>(i)]) && i != vi(Var::v) && i != vi(Var::z))
      throw std::invalid_argument("only v and z may reach to infinity");
  if (relaxed.any() && (reached_after || problem.gap_from))
    throw std::invalid_argument("an unbounded invariant is entered at once, with no jam spacing held as a gap");
  for (const Template& t : templates)
    if (t.reaction_of && problem.domain[vi(Var::e)].lo != problem.domain[vi(Var::e)].hi)
      throw std::invalid_argument("a template whose reaction time is less the step needs one step e, not a dt range");
  if (reached_after == 1 && (initial.kind == InitialKind::premises || problem.gap_from))
    throw std::invalid_argument("an invariant entered after one step needs a box or equilibrium initial set, and no jam spacing as a gap");
  if (reached_after == 1) {
    // The initial states themselves: the principle's first step from every
    // one of them (under no premise: for all time every transition keeps
    // it); then one step lands in I.
    CertifyProblem first = problem;
    first.premises = {};
    first.domain[vi(Var::v)] = initial.v;
    first.domain[vi(Var::z)] = initial.z;
    if (problem.leader.kind != LeaderClass::stationary && initial.v_leader)
      first.domain[vi(Var::v_leader)] = *initial.v_leader;
    first.equilibrium_line = initial.kind == InitialKind::equilibrium;
    out.push_back({"first-step", first});
    CertifyProblem entry = first;
    entry.premises = premises;
    entry.templates = templates;
    entry.question = Question::invariance;
    entry.entry_target = problem.domain;
    out.push_back({"entry", entry});
  } else if (initial.kind != InitialKind::premises) {
    CertifyProblem ini = base;
    ini.question = Question::initial;
    ini.domain[vi(Var::v)] = initial.v;
    ini.domain[vi(Var::z)] = initial.z;
    if (problem.gap_from) {
      // z holds the gap from a ranging jam spacing: every gap of the
      // initial spacings at every value of it (below 0 where some state
      // lies under the jam spacing, which the question then refutes).
      const Range jam = parameter_range(problem, *problem.gap_from);
      ini.domain[vi(Var::z)] = {initial.z.lo - jam.hi, initial.z.hi - jam.lo};
    }
    if (problem.leader.kind != LeaderClass::stationary && initial.v_leader)
      ini.domain[vi(Var::v_leader)] = *initial.v_leader;
    ini.equilibrium_line = initial.kind == InitialKind::equilibrium;
    out.push_back({"initial", ini});
  } else {
    // The initial set is the domain's states where the principle's own
    // premises hold. It lies in I at once when I asks no more of a state
    // (I's premises among those, no template); otherwise that is proved.
    bool among = templates.empty();
    for (PrincipleId id : premises)
      among = among && std::find(problem.premises.begin(), problem.premises.end(), id) != problem.premises.end();
    if (!among) {
      CertifyProblem ini = base;
      ini.question = Question::initial;
      ini.initial_premises = problem.premises;
      out.push_back({"initial", ini});
    }
  }
  // A box or an equilibrium line: its own questions range over it alone.
  // (An initial set of premises is the domain's states where they hold,
  // open ends included.)
  if (initial.kind != InitialKind::premises)
    for (auto& q : out) q.problem.unbounded = {};
  CertifyProblem inv = base;
  inv.question = Question::invariance;
  inv.unbounded = either(problem.unbounded, relaxed);
  // With a core, the outer part T is proved to step into T from where the
  // core does not hold, and the core O into O: then T u O is inductive.
  if (core) inv.outside_of = core->level_set;
  out.push_back({"inductive", inv});
  // On I the principle's obligation must hold whatever its one-step
  // premises say: for all time every transition taken keeps it (a trace's
  // violation is the obligation failing, premises or not).
  CertifyProblem principle = base;
  principle.unbounded = either(problem.unbounded, relaxed);
  if (core) principle.outside_of = core->level_set;
  out.push_back({"principle", principle});
  if (core) {
    CertifyProblem in_core = problem;
    in_core.premises = {};
    in_core.templates = {core->level_set};
    in_core.domain[vi(Var::v)] = core->v;
    in_core.domain[vi(Var::z)] = core->z;
    in_core.unbounded = {};
    in_core.question = Question::invariance;
    out.push_back({"core-inductive", in_core});
    in_core.question = Question::principle;
    out.push_back({"core-principle", in_core});
  }
  return out;
}

namespace {
// The simplest rational (smallest denominator) in [a, b], 0 < a <= b: the
// continued fraction both ends share, then the first term that tells them
// apart, taken in whole numbers (n1/d1 = a, n2/d2 = b, replaced by
// 1/(b - f) and 1/(a - f) after each shared term f), then folded back.
Rational simplest_positive(const Rational& a, const Rational& b) {
  mpz_t n1, d1, n2, d2, f, r, t;
  mpz_inits(n1, d1, n2, d2, f, r, t, nullptr);
  mpz_set(n1, mpq_numref(a.mpq()));
  mpz_set(d1, mpq_denref(a.mpq()));
  mpz_set(n2, mpq_numref(b.mpq()));
  mpz_set(d2, mpq_denref(b.mpq()));
  std::vector<CGAL::Gmpz> terms;
  for (;;) {
    mpz_fdiv_qr(f, r, n1, d1);  // a = f + r/d1
    if (mpz_sgn(r) == 0) {
      terms.emplace_back(f);
      break;
    }
    mpz_add_ui(t, f, 1);
    mpz_mul(t, t, d2);
    if (mpz_cmp(n2, t) >= 0) {  // b >= f + 1
      mpz_add_ui(f, f, 1);
      terms.emplace_back(f);
      break;
    }
    terms.emplace_back(f);
    // (n1, d1) <- d2 / (n2 - f d2) = 1/(b - f); (n2, d2) <- d1 / r = 1/(a - f).
    mpz_mul(t, f, d2);
    mpz_sub(t, n2, t);
    mpz_swap(n2, d1);  // n2 = d1
    mpz_swap(d2, r);   // d2 = r, r = old d2
    mpz_swap(n1, r);   // n1 = old d2
    mpz_swap(d1, t);   // d1 = old n2 - f old d2
  }
  // [t0; t1, ..., tk] = h/k by the convergents' recurrence.
  mpz_t h, hp, k, kp;
  mpz_inits(h, hp, k, kp, nullptr);
  mpz_set_ui(h, 1), mpz_set_ui(hp, 0), mpz_set_ui(k, 0), mpz_set_ui(kp, 1);
  for (const CGAL::Gmpz& term : terms) {
    // (h, hp) <- (term h + hp, h), likewise k.
    mpz_mul(t, term.mpz(), h);
    mpz_add(t, t, hp);
    mpz_swap(hp, h);
    mpz_swap(h, t);
    mpz_mul(t, term.mpz(), k);
    mpz_add(t, t, kp);
    mpz_swap(kp, k);
    mpz_swap(k, t);
  }
  Rational out;
  mpq_set_num(out.mpq(), h);
  mpq_set_den(out.mpq(), k);
  mpq_canonicalize(out.mpq());
  mpz_clears(n1, d1, n2, d2, f, r, t, h, hp, k, kp, nullptr);
  return out;
}
}  // namespace

Rational short_rational_near_middle(const Rational& lo, const Rational& hi) {
  if (!(lo < hi)) return lo;
  const Rational quarter = (hi - lo) / Rational(4);
  const Rational a = lo + quarter, b = hi - quarter;
  if (!(Rational(0) < a) && !(b < Rational(0))) return Rational(0);
  if (b < Rational(0)) return -simplest_positive(-b, -a);
  return simplest_positive(a, b);
}

}  // namespace cfcert
