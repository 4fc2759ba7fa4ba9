#include "cfcert/engine/all_time.hpp"

#include "cfcert/engine/centered.hpp"
#include "cfcert/number/expr.hpp"

#include <algorithm>
#include <cstdio>
#include <chrono>
#include <cmath>
#include <set>
#include <stdexcept>
#include <thread>
#include <type_traits>


namespace cfcert {

namespace {

using Clock = std::chrono::steady_clock;
constexpr int vi(Var x) { return static_cast<int>(x); }
constexpr std::uint64_t quick_steps = 20000;  // per trace, before any invariant is tried
// Half the sides of the box that tubes from an equilibrium line must reach
// inside the grid around where they settle (m/s, m).
const Rational tube_target_v(1, 8), tube_target_z(1, 4);

bool within(const Range& inner, const Range& outer) { return !(inner.lo < outer.lo) && !(outer.hi < inner.hi); }

Bounds bounds_of(const Interval& x) { return {x.inf(), x.sup()}; }
Bounds bounds_of(const FastInterval& x) { return {x.inf(), x.sup()}; }
Bounds bounds_of(const RationalInterval& x);

// n evenly spaced values of a range, ends included, without repeats.
std::vector<Rational> grid(const Range& r, unsigned n) {
  std::vector<Rational> out;
  if (r.lo == r.hi || n < 2) return {r.lo};
  for (unsigned i = 0; i < n; ++i) {
    const Rational q = r.lo + (r.hi - r.lo) * Rational(static_cast<int>(i), static_cast<int>(n - 1));
    if (out.empty() || out.back() != q) out.push_back(q);
  }
  return out;
}

struct Start {
  Rational v, z, v_leader;
};

// Where the principle has premises, the transitions that can break it
// start where they hold, which may be a thin part of the initial set that
// the coarse grid misses (the simplified Gipps model's safe stopping holds
// its premise on the equilibrium line only for v <= 2 m/s): up to
// `premise_starts` more states of a finer grid where they certainly hold,
// spread over those, after the coarse grid's (so its traces come first).
// Only where at most one coarse state has the premises: elsewhere the coarse
// grid already samples them.
constexpr unsigned premise_starts = 4;
constexpr unsigned premise_grid = 65;  // along the equilibrium line; a box's side has 17

void add_premise_starts(const CertifyProblem& pr, std::vector<Start> candidates, std::vector<Start>& out) {
  if (pr.premises.empty()) return;
  const Params<RationalInterval> p = lift_params<RationalInterval>(pr.parameters);
  auto holds = [&](const Start& c) {
    const State<RationalInterval> s{RationalInterval(c.v), RationalInterval(c.z), RationalInterval(c.v_leader)};
    bool ok = true;
    for (PrincipleId id : pr.premises) ok = ok && certainly(state_satisfies(id, p, s));
    return ok;
  };
  if (std::count_if(out.begin(), out.end(), holds) > 1) return;
  std::vector<Start> kept;
  for (const Start& c : candidates) {
    bool known = false;
    for (const Start& o : out) known = known || (o.v == c.v && o.z == c.z && o.v_leader == c.v_leader);
    if (!known && holds(c)) kept.push_back(c);
  }
  if (kept.size() <= premise_starts) {
    out.insert(out.end(), kept.begin(), kept.end());
    return;
  }
  for (unsigned k = 0; k < premise_starts; ++k) out.push_back(kept[k * (kept.size() - 1) / (premise_starts - 1)]);
}

// v and z narrowed to each premise of the form "variable >= constant" or
// "constant >= variable" (read from its symbolic form), within the domain.
void premise_bounds(const CertifyProblem& pr, Range& v, Range& z) {
  sym::Program program;
  sym::ScopedProgram scope(program);
  const Params<sym::Expr> p = lift_params<sym::Expr>(pr.parameters);
  const State<sym::Expr> s{sym::Expr::variable(vi(Var::v)), sym::Expr::variable(vi(Var::z)), sym::Expr::variable(vi(Var::v_leader))};
  for (PrincipleId id : pr.premises) {
    const auto c = premise_condition(id, p, s);
    if (!c) continue;
    const sym::Node& a = program.node(c->lhs.id);
    const sym::Node& b = program.node(c->rhs.id);
    auto narrow = [&](int var, const Rational& bound, bool lower) {
      Range& r = var == vi(Var::v) ? v : z;
      if (lower && r.lo < bound && !(r.hi < bound)) r.lo = bound;
      if (!lower && bound < r.hi && !(bound < r.lo)) r.hi = bound;
    };
    if (a.op == sym::Op::variable && b.op == sym::Op::constant && (a.index == vi(Var::v) || a.index == vi(Var::z)))
      narrow(a.index, b.value, true);
    else if (b.op == sym::Op::variable && a.op == sym::Op::constant && (b.index == vi(Var::v) || b.index == vi(Var::z)))
      narrow(b.index, a.value, false);
  }
}

std::vector<Start> starts(const CertifyProblem& pr, const InitialSet& init, unsigned n) {
  std::vector<Start> out;
  const ParameterSet& ps = pr.parameters;
  const Range vl = init.kind != InitialKind::premises && init.v_leader ? *init.v_leader : pr.domain[vi(Var::v_leader)];
  if (init.kind == InitialKind::equilibrium) {
    auto line = [&](unsigned count) {
      std::vector<Start> states;
      std::vector<Rational> vs = grid(init.v, count);
      std::reverse(vs.begin(), vs.end());  // fastest first
      for (const Rational& v : vs)
        for (const Rational& l : grid(vl, 2)) states.push_back({v, ps[ParameterId::zeta] + ps[ParameterId::tau] * v, l});
      return states;
    };
    out = line(n);
    add_premise_starts(pr, line(premise_grid), out);
    return out;
  }
  Range v = init.kind == InitialKind::box ? init.v : pr.domain[vi(Var::v)];
  Range z = init.kind == InitialKind::box ? init.z : pr.domain[vi(Var::z)];
  // The premises' states: the domain cut down by every premise that bounds
  // v or z by a constant (z >= zeta), so that the grid holds the states at
  // those bounds, where trajectories that break the principle start (at
  // jam spacing and full speed).
  if (init.kind == InitialKind::premises) premise_bounds(pr, v, z);
  const Params<RationalInterval> p = lift_params<RationalInterval>(ps);
  // From the far end first: long approaches are where all-time failures hide.
  std::vector<Rational> vs = grid(v, n), zs = grid(z, n);
  std::reverse(vs.begin(), vs.end());
  std::reverse(zs.begin(), zs.end());
  for (const Rational& a : vs)
    for (const Rational& b : zs)
      for (const Rational& l : grid(vl, 2)) {
        if (init.kind == InitialKind::premises) {
          const State<RationalInterval> s{RationalInterval(a), RationalInterval(b), RationalInterval(l)};
          bool ok = true;
          for (PrincipleId id : pr.premises) ok = ok && certainly(state_satisfies(id, p, s));
          if (!ok) continue;
        }
        out.push_back({a, b, l});
      }
  if (init.kind == InitialKind::box) {
    std::vector<Start> finer;
    std::vector<Rational> fv = grid(v, premise_grid / 4 + 1), fz = grid(z, premise_grid / 4 + 1);
    std::reverse(fv.begin(), fv.end());
    std::reverse(fz.begin(), fz.end());
    for (const Rational& a : fv)
      for (const Rational& b : fz)
        for (const Rational& l : grid(vl, 2)) finer.push_back({a, b, l});
    add_premise_starts(pr, std::move(finer), out);
  }
  return out;
}

Bounds bounds_of(const RationalInterval& x) { return {num::lower(x), num::upper(x)}; }

FastInterval keep_short(const FastInterval& x) { return x; }
RationalInterval keep_short(const RationalInterval& x) { return x.bounded(trace_max_bits, trace_keep_bits); }

bool same(const Interval& a, const Interval& b) { return a.inf() == b.inf() && a.sup() == b.sup(); }
bool same(const FastInterval& a, const FastInterval& b) { return a.inf() == b.inf() && a.sup() == b.sup(); }
bool same(const RationalInterval& a, const RationalInterval& b) {
  return a.lower() == b.lower() && a.upper() == b.upper();
}

enum class TraceEnd { violated, clean, lost };

struct TraceOutcome {
  TraceEnd end = TraceEnd::clean;
  std::optional<TraceViolation> violation;
  std::uint64_t steps = 0;
  // Every transition taken certainly kept the principle (no step undecided).
  bool proved = true;
  bool leader_left = false;  // ended where the scripted leader leaves the domain
  TraceArithmetic arithmetic = TraceArithmetic::interval;  // how the states were enclosed
  Bounds v_end{0, 0}, z_end{0, 0};  // the state after the last step
};

using Box3 = std::array<Interval, 3>;  // v, z, v_leader

Interval to_interval(const FastInterval& x) { return to_protected(x); }
Interval to_interval(const RationalInterval& x) { return Interval(num::lower(x), num::upper(x)); }

}  // namespace

// A trace's states, from its start to where it ended, and how it ended
// (`violated`: the update certainly undefined at the last state).
struct TraceCache::Entry {
  std::vector<Box3> states;
  TraceEnd end = TraceEnd::clean;
  TraceArithmetic arithmetic = TraceArithmetic::interval;
};

std::shared_ptr<const TraceCache::Entry> TraceCache::find(const std::string& key) const {
  auto it = entries_.find(key);
  return it == entries_.end() ? nullptr : it->second;
}

void TraceCache::insert(const std::string& key, std::shared_ptr<const Entry> entry) {
  const std::size_t size = entry->states.size() * sizeof(Box3) + key.size() + 64;
  if (bytes_ + size > max_bytes_) entries_.clear(), bytes_ = 0;
  if (size > max_bytes_) return;
  entries_[key] = std::move(entry);
  bytes_ += size;
}

namespace {

// One trajectory, enclosed in N (FastInterval, under its own rounding
// guard, or RationalInterval): the first step whose transition certainly
// violates an obligation. Ends "lost" when the enclosure can no longer be
// continued soundly (the model possibly undefined on it). With `record`,
// the state boxes are appended to it; with `from` (N = FastInterval), the
// states are taken from a recorded trace instead of being computed.

// The inputs of a trace besides the leader: Krauss's dawdling at every
// step, a range (every sequence in it at once, for a proved trace) or one
// value (one concrete sequence, for a violation); with `deviation`, each
// step is also tried with that other dawdling for one step, so that a
// violation may be the sequence "dawdle until step k, deviation at k".
struct TraceInputs {
  Range dawdle{Rational(0), Rational(0)};
  std::optional<Rational> deviation;
};

template <class N>
TraceOutcome run_trace(const CertifyProblem& pr, const Start& start, const Rational& e_exact,
                       const LeaderScript& script, const AllTimeOptions& options, const TraceInputs& inputs,
                       Clock::time_point deadline = Clock::time_point::max(), std::vector<Box3>* record = nullptr,
                       const TraceCache::Entry* from = nullptr, const CenteredMargins* centered = nullptr) {
  constexpr bool fast = std::is_same_v<N, FastInterval>;
  std::optional<UpwardRounding> upward;
  if constexpr (fast) upward.emplace();
  TraceOutcome out;
  out.arithmetic = from   ? from->arithmetic
                   : fast ? TraceArithmetic::interval
                          : TraceArithmetic::exact;
  // Over a parameter box, every step for every value in it.
  const Params<N> p = problem::params_over_box<N>(pr);
  const N e = num::lift<N>(e_exact), eta = problem::enclosure_of<N>(inputs.dawdle);
  const bool disturbed = model_info(pr.model, pr.parameters).has_disturbance;
  const Range& leader_range = pr.domain[vi(Var::v_leader)];
  const Range& leader_next_range = pr.domain[vi(Var::v_leader_next)];
  State<N> s{num::lift<N>(start.v), num::lift<N>(start.z),
             script.kind == LeaderKind::stationary ? N(0) : num::lift<N>(start.v_leader)};
  const std::uint64_t limit = std::min<std::uint64_t>(
      options.max_steps, static_cast<std::uint64_t>(floor_to_long(options.horizon / e_exact)));
  const bool two = is_two_step(pr.principle);
  for (std::uint64_t k = 0; k < limit; ++k) {
    if constexpr (fast)
      if (from) s = State<N>{to_fast(from->states[k][0]), to_fast(from->states[k][1]), to_fast(from->states[k][2])};
    if (record) record->push_back({to_interval(s.v), to_interval(s.z), to_interval(s.v_leader)});
    if (k % 256 == 0) {
      if (k) count_progress(&ProgressCounters::steps, options.progress, 256);
      if (Clock::now() > deadline) {
        out.end = TraceEnd::lost;
        return out;
      }
    }
    // The leader must stay one the spec admits: its speed in the domain
    // (a bounded class's script brakes at max_decel, which a narrowed
    // v_leader_next range may exclude). Past that the trace says nothing.
    if (pr.leader.kind != LeaderClass::stationary) {
      const N vl_next = scripted_leader_speed<N>(script, start.v_leader, k, e_exact);
      const bool admitted = !(num::lower(s.v_leader) < leader_range.lo) && !(leader_range.hi < num::upper(s.v_leader)) &&
                            (pr.leader.kind != LeaderClass::bounded ||
                             (!(num::lower(vl_next) < leader_next_range.lo) && !(leader_next_range.hi < num::upper(vl_next))));
      if (!admitted) {
        out.end = TraceEnd::lost;
        out.leader_left = true;
        return out;
      }
    }
    const Update<N> u = evaluate(pr.model, p, s, e, eta);
    auto violation = [&](const std::string& name, const std::string& formula, Bounds lhs, Bounds rhs,
                         const std::optional<Rational>& deviated = std::nullopt, const char* relation = "") {
      TraceViolation v;
      v.v0 = start.v, v.z0 = start.z, v.v_leader0 = start.v_leader;
      v.step = k;
      v.time = Rational(static_cast<long>(k)) * e_exact;
      v.obligation = name, v.formula = formula;
      v.v = bounds_of(s.v), v.z = bounds_of(s.z), v.v_leader = bounds_of(s.v_leader);
      v.lhs = lhs, v.rhs = rhs, v.relation = relation;
      v.setup.model = pr.model;
      v.setup.parameters = pr.parameters;
      v.setup.dt = e_exact;
      v.setup.duration = Rational(static_cast<long>(k + (two ? 2 : 1))) * e_exact;
      v.setup.v0 = start.v, v.setup.z0 = start.z;
      v.setup.leader = script;
      v.setup.leader.speed = start.v_leader;
      if (v.setup.leader.kind == LeaderKind::bounded) v.setup.leader.kind = LeaderKind::braking;
      v.setup.dawdle = inputs.dawdle.lo;
      if (deviated) v.setup.dawdle_changes = {{k, *deviated}, {k + 1, inputs.dawdle.lo}};
      out.end = TraceEnd::violated;
      out.violation = v;
    };
    out.steps = k + 1;
    if (pr.principle == PrincipleId::well_defined && certainly_not(u.defined)) {
      violation("defined", std::string("the update is defined (") + to_string(u.issue) + ")", {}, {});
      return out;
    }
    if (!certainly(u.defined)) {
      out.end = TraceEnd::lost;
      return out;
    }
    const N vl_next = scripted_leader_speed<N>(script, start.v_leader, k, e_exact);
    Transition<N> t{s, e, u.v_next, vl_next};
    if (two) {
      const Update<N> u2 = evaluate(pr.model, p, t.next_state(), e, eta);
      if (!certainly(u2.defined)) {
        out.end = TraceEnd::lost;
        return out;
      }
      t.v_next2 = u2.v_next;
      t.v_leader_next2 = scripted_leader_speed<N>(script, start.v_leader, k + 1, e_exact);
    }
    std::size_t index = 0;
    for (const auto& o : obligations(pr.principle, p, t, pr.options)) {
      const std::size_t at = index++;
      if (o.definedness) continue;
      Tri premises(true);
      for (const auto& c : o.premises) premises = premises & c.holds();
      if (certainly(premises) && certainly_not(o.conclusion.holds())) {
        const auto sides = formula_sides(o);
        violation(o.name, o.formula, bounds_of(sides.left), bounds_of(sides.right), std::nullopt, sides.relation);
        return out;
      }
      if (!certainly_not(premises) && !certainly(o.conclusion.holds())) {
        bool held = false;
        // The margin's mean-value form over the box, where the transition
        // is the one the problem builds (a leader whose class fixes its
        // next speed) and one dawdling value.
        if constexpr (fast)
          if (centered && (pr.leader.kind == LeaderClass::stationary || pr.leader.kind == LeaderClass::constant) &&
              inputs.dawdle.lo == inputs.dawdle.hi) {
            std::vector<Interval> x(var_count, Interval(0));
            problem::parameter_box_into(pr, x);
            x[vi(Var::v)] = to_interval(s.v), x[vi(Var::z)] = to_interval(s.z);
            x[vi(Var::v_leader)] = x[vi(Var::v_leader_next)] = x[vi(Var::v_leader_next2)] = to_interval(s.v_leader);
            x[vi(Var::e)] = num::lift<Interval>(e_exact);
            x[vi(Var::dawdle)] = x[vi(Var::dawdle2)] = num::lift<Interval>(inputs.dawdle.lo);
            held = centered->holds(at, x);
          }
        if (!held) out.proved = false;
      }
    }
    // The same state, dawdling otherwise for this one step.
    if (disturbed && inputs.deviation && !two) {
      const Update<N> ud = evaluate(pr.model, p, s, e, num::lift<N>(*inputs.deviation));
      if (certainly(ud.defined)) {
        const Transition<N> td{s, e, ud.v_next, vl_next};
        for (const auto& o : obligations(pr.principle, p, td, pr.options)) {
          if (o.definedness) continue;
          Tri premises(true);
          for (const auto& c : o.premises) premises = premises & c.holds();
          if (certainly(premises) && certainly_not(o.conclusion.holds())) {
            const auto sides = formula_sides(o);
            violation(o.name, o.formula, bounds_of(sides.left), bounds_of(sides.right), inputs.deviation,
                      sides.relation);
            return out;
          }
        }
      } else if (pr.principle == PrincipleId::well_defined && certainly_not(ud.defined)) {
        violation("defined", std::string("the update is defined (") + to_string(ud.issue) + ")", {}, {}, inputs.deviation);
        return out;
      }
    }
    if (from) {
      // The recorded trace goes no further: as it ended, so does this one.
      if (k + 1 >= from->states.size()) {
        out.end = from->end == TraceEnd::clean ? TraceEnd::clean : TraceEnd::lost;
        const Box3& last = from->states.back();
        out.v_end = bounds_of(last[0]), out.z_end = bounds_of(last[1]);
        return out;
      }
      out.v_end = bounds_of(from->states[k + 1][0]), out.z_end = bounds_of(from->states[k + 1][1]);
      continue;
    }
    State<N> next = t.next_state();
    next.v = keep_short(next.v);
    next.z = keep_short(next.z);
    // A discrete-time blow-up (the IDM's braking as z -> zeta' can fling the
    // state to absurd values, whose exact numbers then grow without bound):
    // past 1e4 m/s or 1e7 m the trace says nothing more about the principle.
    if (num::upper(next.v) > 1e4 || num::lower(next.v) < -1e4 || num::upper(next.z) > 1e7 || num::lower(next.z) < -1e7) {
      out.end = TraceEnd::lost;
      return out;
    }
    const bool fixed = same(next.v, s.v) && same(next.z, s.z) && same(next.v_leader, s.v_leader);
    s = next;
    out.v_end = bounds_of(s.v), out.z_end = bounds_of(s.z);
    if (fixed) break;  // at rest for good: nothing changes any more
  }
  if (record) record->push_back({to_interval(s.v), to_interval(s.z), to_interval(s.v_leader)});
  return out;
}

// A trace over the whole parameter box, for a lead-in: its states
// enclosed by the QR method with every ranging parameter an interval (in
// boxes under a range of dawdling, which must hold for every sequence),
// every step's obligations checked over the box. Empty, with a note, when
// it is not proved to its end. (A violation over the box is not reported
// as one: a violation names one parameter point, which the point traces
// look for.)
std::optional<TraceOutcome> trace_over_box(const CertifyProblem& problem, const Start& start, const Rational& step,
                                           const LeaderScript& leader, const AllTimeOptions& options,
                                           const TraceInputs& inputs, bool dawdle_range, Clock::time_point deadline,
                                           AllTimeResult& out) {
  TraceOutcome t;
  if (dawdle_range) {
    t = run_trace<FastInterval>(problem, start, step, leader, options, inputs, deadline);
  } else {
    const std::uint64_t limit =
        std::min<std::uint64_t>(options.max_steps, static_cast<std::uint64_t>(floor_to_long(options.horizon / step)));
    EnclosedTrace q = enclose_trajectory(problem.model, problem.parameters, start.v, start.z, start.v_leader, step, leader,
                                         limit, deadline, inputs.dawdle.lo, parameter_ranges(problem));
    out.steps += q.steps;
    if (q.end != EnclosureEnd::horizon && q.end != EnclosureEnd::at_rest) {
      out.notes.push_back("the trace over the parameter box could not be enclosed past step " + std::to_string(q.steps) +
                          (q.end == EnclosureEnd::undefined ? " (the model is undefined on its box)" : ""));
      return std::nullopt;
    }
    TraceCache::Entry entry;
    entry.states = std::move(q.states);
    entry.arithmetic = TraceArithmetic::qr;
    t = run_trace<FastInterval>(problem, start, step, leader, options, inputs, deadline, nullptr, &entry);
  }
  out.steps += t.steps;
  if (t.end != TraceEnd::clean || !t.proved) {
    out.notes.push_back("the trace over the parameter box is not proved at every step (" + std::to_string(t.steps) +
                        " steps)");
    return std::nullopt;
  }
  return t;
}

// The initial set's leader speeds, for a grid's target (the grid works
// out what the class reaches from them).
std::optional<Range> initial_leader(const InitialSet& initial) {
  if (initial.kind == InitialKind::premises) return std::nullopt;
  return initial.v_leader;
}

std::string trace_key(const CertifyProblem& pr, const Start& st, const Rational& e, const LeaderScript& l,
                      std::uint64_t limit) {
  std::string key = std::string(model_info(pr.model, pr.parameters).name);
  for (const auto& info : parameter_table()) key += " " + to_exact_string(pr.parameters[info.id]);
  key += " | " + to_exact_string(st.v) + " " + to_exact_string(st.z) + " " + to_exact_string(st.v_leader) + " " +
         to_exact_string(e) + " " + to_string(l.kind) + " " + to_exact_string(l.speed) + " " + to_exact_string(l.decel) +
         " " + std::to_string(limit);
  return key;
}

// Where traces look over a parameter box: its middle, then its corners
// (every corner for up to two parameters, else the lowest and highest).
std::vector<std::vector<Rational>> parameter_points(const CertifyProblem& pr) {
  const std::size_t n = pr.ranged.size();
  std::vector<Range> box;
  for (std::size_t k = 0; k < n; ++k) box.push_back(pr.domain[static_cast<std::size_t>(first_parameter_var) + k]);
  std::vector<std::vector<Rational>> out;
  auto add = [&](std::vector<Rational> x) {
    if (std::find(out.begin(), out.end(), x) == out.end()) out.push_back(std::move(x));
  };
  std::vector<Rational> middle;
  for (const Range& r : box) middle.push_back(short_rational_near_middle(r.lo, r.hi));
  add(middle);
  if (n <= 2) {
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      std::vector<Rational> corner;
      for (std::size_t k = 0; k < n; ++k) corner.push_back(mask >> k & 1u ? box[k].hi : box[k].lo);
      add(corner);
    }
  } else {
    std::vector<Rational> lo, hi;
    for (const Range& r : box) lo.push_back(r.lo), hi.push_back(r.hi);
    add(lo), add(hi);
  }
  return out;
}

// "beta = 19/2, " for a trace at a parameter point ("" with none ranging).
std::string point_text(const CertifyProblem& ranged, const CertifyProblem& at) {
  std::string out;
  for (ParameterId id : ranged.ranged) out += std::string(parameter_info(id).name) + " = " + to_exact_string(at.parameters[id]) + ", ";
  return out;
}

// Stage 4 of certify_all_time(): the grid and the tubes, or nothing (with
// a note in out). `settled`: a trace from the line to its end, whose last
// state centres the grid.
std::optional<std::pair<GridResult, std::vector<LeadIn>>> tubes_into_grid(
    const CertifyProblem& problem, const InitialSet& initial, const Rational& step, const LeaderScript& leader,
    const AllTimeOptions& options, const TraceInputs& inputs, const TraceOutcome& settled, Clock::time_point deadline,
    AllTimeResult& out) {
  const ParameterSet& ps = problem.parameters;
  // Every principle premise must hold on the whole line, as for a lead-in.
  {
    const Params<RationalInterval> p = lift_params<RationalInterval>(ps);
    const RationalInterval v(initial.v.lo, initial.v.hi);
    const State<RationalInterval> s{v, num::lift<RationalInterval>(ps[ParameterId::zeta]) +
                                           num::lift<RationalInterval>(ps[ParameterId::tau]) * v,
                                    RationalInterval(Rational(0))};
    if (const auto own = premise_condition(problem.principle, p, s); own && !certainly(own->holds())) return std::nullopt;
  }
  // T, and the grid around it: regions centred on the settling state, on
  // a 1/64 lattice, growing.
  const Rational cv = Rational(static_cast<long>(std::floor(settled.v_end.mid() * 64)), 64L);
  const Rational cz = Rational(static_cast<long>(std::floor(settled.z_end.mid() * 64)), 64L);
  GridTarget target;
  target.kind = GridTarget::box;
  target.v = {cv - tube_target_v, cv + tube_target_v};
  target.z = {cz - tube_target_z, cz + tube_target_z};
  std::optional<GridResult> grid;
  for (const Rational& r : {Rational(1, 2), Rational(1)}) {
    if (Clock::now() > deadline) return std::nullopt;
    GridOptions g = options.tail_grid_options;
    g.max_leaves = std::min<std::uint64_t>(g.max_leaves, options.tube_grid_leaves);
    g.progress = options.progress;
    if (options.invariant_seconds > 0) g.seconds = options.invariant_seconds;
    if (deadline != Clock::time_point::max())
      g.seconds = std::min(g.seconds > 0 ? g.seconds : 1e18,
                           std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count()));
    GridResult res = grid_invariant(problem, {cv - r, cv + r}, {cz - r, cz + r}, target, g);
    if (res.verdict == Verdict::certified) {
      grid = std::move(res);
      break;
    }
    out.notes.push_back("grid invariant within " + to_exact_string(r) + " of where the traces settle, for tubes from the line: " +
                        std::to_string(res.invariant.size()) + " of " + std::to_string(res.leaves) + " cells invariant; " + res.note);
    if (res.invariant.empty()) break;  // no cell at all near the stop: a wider region will not hold one either
  }
  if (!grid) return std::nullopt;
  const std::array<Interval, 2> into{enclosing_interval(target.v), enclosing_interval(target.z)};
  const std::uint64_t limit =
      std::min<std::uint64_t>(options.max_steps, static_cast<std::uint64_t>(floor_to_long(options.horizon / step)));
  const CenteredMargins centered(problem);
  // Each of the first segments with its halvings, on its own (two at a time
  // on the two cores; the cache is only read meanwhile), with its share of
  // the tube budget, so nothing depends on timing but the deadline.
  const unsigned n = initial.v.lo == initial.v.hi ? 1 : std::max(1u, options.tube_segments);
  const std::uint64_t share = std::max<std::uint64_t>(1, options.max_tubes / n);
  struct Part {
    std::vector<LeadIn> tubes;
    std::vector<std::pair<std::string, std::shared_ptr<const TraceCache::Entry>>> made;
    std::uint64_t steps = 0, tried = 0;
    std::string lost;  // empty: proved
  };
  std::vector<Part> parts(n);
  // One segment's tube, halved where it is lost; false when the budget or
  // the halvings run out.
  auto prove = [&](auto& self, Part& part, const Range& seg, unsigned halvings) -> bool {
    if (part.tried >= share || Clock::now() > deadline) {
      part.lost = part.tried >= share ? "the budget of " + std::to_string(share) + " tubes per first segment ran out"
                                      : "the time limit ran out";
      return false;
    }
    ++part.tried;
    const std::string key = "tube " + trace_key(problem, Start{seg.lo, seg.hi, Rational(0)}, step, leader, limit);
    std::shared_ptr<const TraceCache::Entry> entry = options.cache->find(key);
    if (!entry) {
      EnclosedTrace q = enclose_equilibrium_segment(problem.model, ps, seg, step, leader, limit, into, options.tube_width, deadline);
      part.steps += q.steps;
      auto made = std::make_shared<TraceCache::Entry>();
      made->states = std::move(q.states);
      made->end = q.end == EnclosureEnd::reached ? TraceEnd::clean : TraceEnd::lost;
      made->arithmetic = TraceArithmetic::qr;
      if (Clock::now() <= deadline) part.made.emplace_back(key, made);
      entry = made;
    }
    bool ok = entry->end == TraceEnd::clean;
    if (ok) {
      const Start start{seg.lo, ps[ParameterId::zeta] + ps[ParameterId::tau] * seg.lo, Rational(0)};
      const TraceOutcome t =
          run_trace<FastInterval>(problem, start, step, leader, options, inputs, deadline, nullptr, entry.get(), &centered);
      part.steps += t.steps;
      ok = t.end == TraceEnd::clean && t.proved;
    }
    if (ok) {
      LeadIn l;
      l.v0 = seg.lo, l.v0_to = seg.hi;
      l.z0 = ps[ParameterId::zeta] + ps[ParameterId::tau] * seg.lo;
      l.v_leader0 = Rational(0);
      l.e = step;
      l.steps = entry->states.size() - 1;
      l.arithmetic = TraceArithmetic::qr;
      l.v_end = bounds_of(entry->states.back()[0]), l.z_end = bounds_of(entry->states.back()[1]);
      part.tubes.push_back(l);
      return true;
    }
    if (halvings == 0 || seg.lo == seg.hi) {
      part.lost = "the tube from v in [" + to_exact_string(seg.lo) + ", " + to_exact_string(seg.hi) +
                  "] is not proved into the grid, and is halved no further";
      return false;
    }
    const Rational m = (seg.lo + seg.hi) / Rational(2);
    return self(self, part, Range{seg.lo, m}, halvings - 1) && self(self, part, Range{m, seg.hi}, halvings - 1);
  };
  auto work = [&](unsigned first) {
    for (unsigned k = first; k < n; k += 2) {
      const Range seg{initial.v.lo + (initial.v.hi - initial.v.lo) * Rational(static_cast<int>(k), static_cast<int>(n)),
                      initial.v.lo + (initial.v.hi - initial.v.lo) * Rational(static_cast<int>(k + 1), static_cast<int>(n))};
      prove(prove, parts[k], seg, options.tube_halvings);
    }
  };
  {
    std::thread second(work, 1u);
    work(0);
    second.join();
  }
  std::vector<LeadIn> tubes;
  for (Part& part : parts) {
    out.steps += part.steps;
    for (auto& [key, entry] : part.made) options.cache->insert(key, entry);
  }
  for (Part& part : parts) {
    if (!part.lost.empty()) {
      out.notes.push_back("tubes from the equilibrium line into a grid invariant: " + std::to_string(tubes.size()) +
                          " proved, then " + part.lost);
      return std::nullopt;
    }
    tubes.insert(tubes.end(), part.tubes.begin(), part.tubes.end());
  }
  return std::make_pair(std::move(*grid), std::move(tubes));
}


// The IDM's two-part invariants behind a stopped car (docs/all-time.md, "A
// core round the stop"): T = {v >= 0, z - zeta' >= k s*(v)} holds the
// approach, where the IDM brakes at alpha (1/k^2 - 1) or more as the gap
// closes to k s*; k solves 1/k - k >= sqrt(beta/alpha) over the parameter
// box (what the continuous-time flow needs on T's edge), with room. T fails
// only near the stop (v small, gap below s0), which the core, an energy
// level set, holds; levels a little above s0 (k + 1/k), the energy at T's
// lowest corner.
std::vector<std::pair<Template, Core>> desired_gap_candidates(const CertifyProblem& problem) {
  std::vector<std::pair<Template, Core>> out;
  const double alpha_lo = to_nearest_double(parameter_range(problem, ParameterId::alpha).lo);
  const double alpha_hi = to_nearest_double(parameter_range(problem, ParameterId::alpha).hi);
  const double beta_hi = to_nearest_double(parameter_range(problem, ParameterId::beta).hi);
  const Rational s0_exact = problem.parameters[ParameterId::zeta] - problem.parameters[ParameterId::zeta_min];
  const double s0 = to_nearest_double(s0_exact);
  if (!(alpha_lo > 0) || !(beta_hi > 0) || !(s0 > 0)) return out;
  const double q = std::sqrt(beta_hi / alpha_lo);
  const double k0 = (std::sqrt(q * q + 4) - q) / 2;
  Template gap{Template::desired_gap};
  gap.k = short_rational_near_middle(rational_from_double(0.88 * k0), rational_from_double(0.94 * k0));
  const double k = to_nearest_double(gap.k);
  for (double f : {1.2, 1.6}) {
    const double level = f * s0 * (k + 1 / k);
    Core core;
    core.level_set.level = short_rational_near_middle(rational_from_double(level), rational_from_double(level * 1.02));
    core.level_set.tilt = Rational(1) / Rational(5);
    const double tilt = 0.2;
    const double c = to_nearest_double(core.level_set.level) + alpha_hi * tilt * tilt / 2;
    const double root = std::sqrt(std::max(0.0, c * c - 4 * s0 * s0));
    const double g_lo = (c - root) / 2, g_hi = (c + root) / 2;
    const double v_hi = alpha_hi * tilt + std::sqrt(alpha_hi * alpha_hi * tilt * tilt + 2 * alpha_hi * (c - 2 * s0));
    const Rational zeta_min = problem.parameters[ParameterId::zeta_min];
    core.z = {zeta_min + short_rational_near_middle(rational_from_double(0.9 * g_lo), rational_from_double(0.97 * g_lo)),
              zeta_min + short_rational_near_middle(rational_from_double(1.01 * g_hi + 0.01), rational_from_double(1.05 * g_hi + 0.02))};
    const Rational v = short_rational_near_middle(rational_from_double(1.01 * v_hi + 0.01), rational_from_double(1.05 * v_hi + 0.02));
    core.v = {-v, v};
    if (!core_box_holds_level_set(problem, core, {PrincipleId::minimum_jam_spacing}).empty()) continue;
    out.emplace_back(gap, core);
  }
  return out;
}
}  // namespace

AllTimeResult certify_all_time(const CertifyProblem& problem, const InitialSet& initial, const LeaderScript& script,
                               const AllTimeOptions& given, const CertifyBudget& budget) {
  const auto t0 = Clock::now();
  // The principle's time limit bounds every phase below (0: none).
  const Clock::time_point deadline =
      budget.time_limit > 0
          ? t0 + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(budget.time_limit))
          : Clock::time_point::max();
  auto seconds_left = [&] { return std::max(1e-3, std::chrono::duration<double>(deadline - Clock::now()).count()); };
  auto out_of_time = [&] { return Clock::now() > deadline; };
  TraceCache own;  // when the caller shares none: traces to the horizon go through it all the same
  AllTimeOptions options = given;
  if (!options.cache) options.cache = &own;
  AllTimeResult out;
  if (initial.kind == InitialKind::box && (!within_domain(problem, Var::v, initial.v) || !within_domain(problem, Var::z, initial.z)))
    throw std::invalid_argument("the initial box does not lie in the domain");
  if (initial.v_leader && problem.leader.kind != LeaderClass::stationary &&
      !within(*initial.v_leader, problem.domain[vi(Var::v_leader)]))
    throw std::invalid_argument("the initial leader speeds do not lie in the domain");
  if (initial.kind == InitialKind::equilibrium) {
    // Every equilibrium state of every parameter value (zeta, tau > 0, v >= 0).
    const Range zeta = parameter_range(problem, ParameterId::zeta), tau = parameter_range(problem, ParameterId::tau);
    const Range z{zeta.lo + tau.lo * initial.v.lo, zeta.hi + tau.hi * initial.v.hi};
    if (!within_domain(problem, Var::v, initial.v) || !within_domain(problem, Var::z, z))
      throw std::invalid_argument("the initial equilibrium states do not lie in the domain");
  }

  // Defined at every state: nothing a trajectory does can break it.
  if (problem.principle == PrincipleId::well_defined && problem.ranged.empty() &&
      problem::defined_everywhere(problem.model, problem.parameters)) {
    out.verdict = Verdict::certified;
    out.method = "defined everywhere";
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }

  // 0. Short traces first: most violations show within seconds of simulated
  // time, and finding one there spares the invariant questions' budgets.
  // Each trace is one concrete input sequence inside the spec's ranges:
  // a constant step (either end of a dt range) and a constant dawdling
  // (either end of its range), each step also tried with the other
  // dawdling for that one step.
  const Range e = problem.domain[vi(Var::e)];
  std::vector<Rational> steps;
  if (Rational(0) < e.hi) steps.push_back(e.hi);
  if (Rational(0) < e.lo && e.lo != e.hi) steps.push_back(e.lo);
  const Range dawdling = problem.domain[vi(Var::dawdle)];
  const bool disturbed = model_info(problem.model, problem.parameters).has_disturbance;
  struct Run {
    Rational step, dawdle;
    TraceInputs inputs;
  };
  std::vector<Run> runs;
  for (const Rational& step : steps) {
    std::vector<Rational> values = {dawdling.lo};
    if (disturbed && dawdling.lo != dawdling.hi) values.push_back(dawdling.hi);
    for (const Rational& d : values) {
      Run r{step, disturbed ? d : Rational(0), {}};
      r.inputs.dawdle = {r.dawdle, r.dawdle};
      if (disturbed && dawdling.lo != dawdling.hi) r.inputs.deviation = d == dawdling.lo ? dawdling.hi : dawdling.lo;
      runs.push_back(r);
    }
  }
  // Every dawdling sequence at once: the inputs of a proved trace.
  TraceInputs all_inputs;
  all_inputs.dawdle = disturbed ? dawdling : Range{Rational(0), Rational(0)};
  LeaderScript leader = script;
  if (problem.leader.kind == LeaderClass::bounded) {
    leader.kind = LeaderKind::braking;
    leader.decel = problem.leader.max_decel ? *problem.leader.max_decel : Rational(1000);
  }
  // The problems traces follow: this one, or over a parameter box one per
  // point parameter_points() picks (a violation is then at that point).
  std::vector<CertifyProblem> trace_problems;
  if (problem.ranged.empty()) trace_problems.push_back(problem);
  else
    for (const auto& x : parameter_points(problem)) trace_problems.push_back(at_parameter_point(problem, x));
  const CertifyProblem* traced = &trace_problems.front();
  std::uint64_t exact_left = options.exact_steps;  // exact steps left for this question
  std::optional<TraceOutcome> last;  // of the last trace run
  // The states of a trace to the horizon, computed once for the cache: in
  // boxes; where they grow too wide, by the QR method; where that fails
  // too, exactly within `exact_budget` steps (pure: run in parallel for
  // several starts).
  struct Made {
    std::shared_ptr<TraceCache::Entry> entry = std::make_shared<TraceCache::Entry>();
    std::uint64_t steps = 0, exact_steps = 0;
  };
  auto make_trace = [&](const Start& st, const Run& run, const AllTimeOptions& o, std::uint64_t exact_budget,
                        Clock::time_point exact_deadline) {
    Made m;
    const Rational& step = run.step;
    TraceInputs states_only = run.inputs;
    states_only.deviation.reset();
    const std::uint64_t limit =
        std::min<std::uint64_t>(o.max_steps, static_cast<std::uint64_t>(floor_to_long(o.horizon / step)));
    CertifyProblem dynamics = *traced;  // no obligation but definedness: the states only
    dynamics.principle = PrincipleId::well_defined;
    TraceOutcome r = run_trace<FastInterval>(dynamics, st, step, leader, o, states_only, deadline, &m.entry->states);
    m.steps += r.steps;
    // Boxes that grew too wide to go on, or that reached the end wide (a
    // spiral settling more slowly than it wraps): again in a rotating frame.
    const Box3& end = m.entry->states.back();
    const bool wide = end[0].sup() - end[0].inf() > 1e-6 || end[1].sup() - end[1].inf() > 1e-6;
    if (r.end == TraceEnd::lost || (r.end == TraceEnd::clean && wide)) {
      EnclosedTrace q = enclose_trajectory(traced->model, traced->parameters, st.v, st.z, st.v_leader, step, leader,
                                           limit, exact_deadline, run.dawdle);
      m.steps += q.steps;
      const TraceEnd q_end = q.end == EnclosureEnd::undefined ? TraceEnd::violated
                             : q.end == EnclosureEnd::lost || q.end == EnclosureEnd::diverged ? TraceEnd::lost
                                                                                               : TraceEnd::clean;
      // Kept unless the boxes reached the end and it did not.
      if (r.end == TraceEnd::lost || q_end != TraceEnd::lost) {
        m.entry->states = std::move(q.states);
        m.entry->arithmetic = TraceArithmetic::qr;
        r.end = q_end;
      }
    }
    if (r.end == TraceEnd::lost && exact_budget > 0) {
      std::vector<Box3> states;
      AllTimeOptions exact = o;
      exact.max_steps = std::min(limit, exact_budget);
      TraceOutcome x = run_trace<RationalInterval>(dynamics, st, step, leader, exact, states_only, exact_deadline, &states);
      m.steps += x.steps;
      m.exact_steps = x.steps;
      // Cut short by the budget, not at rest: it did not reach the horizon.
      const std::size_t n = states.size();
      const bool at_rest = n >= 2 && same(states[n - 1][0], states[n - 2][0]) && same(states[n - 1][1], states[n - 2][1]);
      if (x.end == TraceEnd::clean && x.steps < limit && !at_rest) x.end = TraceEnd::lost;
      // Kept if it ends the trace, or goes further than the QR enclosure did.
      if (x.end != TraceEnd::lost || states.size() > m.entry->states.size()) {
        m.entry->states = std::move(states);
        m.entry->arithmetic = TraceArithmetic::exact;
        r = x;
      }
    }
    m.entry->end = r.end;
    return m;
  };
  auto key_of = [&](const Start& st, const Run& run, const AllTimeOptions& o) {
    const std::uint64_t limit =
        std::min<std::uint64_t>(o.max_steps, static_cast<std::uint64_t>(floor_to_long(o.horizon / run.step)));
    return trace_key(*traced, st, run.step, leader, limit) + " dawdle " + to_exact_string(run.dawdle);
  };
  // One trace, with nothing shared written (so two can run at once). With
  // exact_reruns: its states from the cache when it has them, else made
  // (make_trace), then checked; without: in plain intervals only.
  struct Traced {
    TraceOutcome t;
    std::uint64_t steps = 0, exact_steps = 0;
    std::shared_ptr<TraceCache::Entry> made;  // to put in the cache
    bool hit = false;
  };
  std::set<std::string> made_here;  // traces this call put in the cache
  auto one_trace = [&](const Start& st, const Run& run, const AllTimeOptions& o, bool exact_reruns,
                       std::uint64_t exact_budget, Clock::time_point exact_deadline) {
    Traced r;
    const Rational& step = run.step;
    if (exact_reruns) {
      const std::string key = key_of(st, run, o);
      std::shared_ptr<const TraceCache::Entry> entry = o.cache->find(key);
      if (entry) {
        r.hit = !made_here.count(key);
      } else {
        Made m = make_trace(st, run, o, exact_budget, exact_deadline);
        r.steps += m.steps, r.exact_steps = m.exact_steps;
        r.made = m.entry;
        entry = m.entry;
      }
      r.t = run_trace<FastInterval>(*traced, st, step, leader, o, run.inputs, deadline, nullptr, entry.get());
      r.steps += r.t.steps;
      return r;
    }
    r.t = run_trace<FastInterval>(*traced, st, step, leader, o, run.inputs, deadline);
    r.steps += r.t.steps;
    return r;
  };
  // Every start at every step, two at a time on the two cores, each of a
  // pair with half the exact budget left (so nothing depends on timing);
  // outcomes are taken in the starts' order. True when a violation is found
  // (then in out).
  auto search_traces = [&](const AllTimeOptions& o, bool exact_reruns) {
    const auto exact_deadline = std::min(deadline, Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                                                 std::chrono::duration<double>(options.exact_seconds)));
    for (const CertifyProblem& at : trace_problems) {
    traced = &at;
    const std::vector<Start> all = starts(at, initial, options.grid);
    for (const Run& run : runs)
      for (std::size_t i = 0; i < all.size(); i += 2) {
        const std::size_t n = std::min<std::size_t>(2, all.size() - i);
        const std::uint64_t share = exact_left / n;
        std::vector<Traced> pair(n);
        std::thread second;
        if (n == 2)
          second = std::thread([&] { pair[1] = one_trace(all[i + 1], run, o, exact_reruns, share, exact_deadline); });
        pair[0] = one_trace(all[i], run, o, exact_reruns, share, exact_deadline);
        if (second.joinable()) second.join();
        for (std::size_t k = 0; k < n; ++k) {
          const Start& st = all[i + k];
          Traced& r = pair[k];
          ++out.traces;
          out.steps += r.steps;
          exact_left -= std::min(exact_left, r.exact_steps);
          if (r.made && !out_of_time()) {  // a trace cut short by the clock is not kept for the next principle
            ++o.cache->misses;
            o.cache->insert(key_of(st, run, o), r.made);
            made_here.insert(key_of(st, run, o));
          } else if (r.hit) {
            ++o.cache->hits;
          }
          const TraceOutcome& t = r.t;
          last = t;
          if (exact_reruns && t.end == TraceEnd::lost)
            out.notes.push_back("the trace from " + point_text(problem, at) + "v = " + to_exact_string(st.v) + ", z = " + to_exact_string(st.z) +
                                (t.leader_left ? " stopped where its leader leaves the domain"
                                               : " could not be enclosed to its end"));
          if (t.violation) {
            out.verdict = Verdict::violated;
            out.method = "trace";
            out.violation = t.violation;
            for (ParameterId id : problem.ranged) out.violation->parameter_point.push_back({id, at.parameters[id]});
            out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
            return true;
          }
        }
      }
    }
    traced = &trace_problems.front();
    return false;
  };
  AllTimeOptions brief = options;
  brief.max_steps = std::min<std::uint64_t>(options.max_steps, quick_steps);
  if (search_traces(brief, false)) return out;

  // 1. An inductive invariant: the premises; then, for box and equilibrium
  // initial sets, the premises with comfort jam spacing and forward travel
  // (a stronger set is fine if the initial set lies in it), alone and with
  // each template.
  struct Candidate {
    Candidate(std::vector<PrincipleId> p, std::vector<Template> t, unsigned r = 0, Unbounded u = {},
              std::optional<Core> c = std::nullopt)
        : premises(std::move(p)), templates(std::move(t)), reached_after(r), relaxed(u), core(std::move(c)) {}
    std::vector<PrincipleId> premises;
    std::vector<Template> templates;
    unsigned reached_after = 0;
    Unbounded relaxed;
    std::optional<Core> core;
  };
  std::vector<Candidate> candidates = {Candidate(problem.premises, {})};
  if (initial.kind != InitialKind::premises) {
    std::vector<PrincipleId> stronger = problem.premises;
    for (PrincipleId id : {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel})
      if (std::find(stronger.begin(), stronger.end(), id) == stronger.end()) stronger.push_back(id);
    if (stronger != problem.premises) candidates.emplace_back(stronger, std::vector<Template>{});
    // The principle's own premise form need not be inductive (Newell's
    // minimum time gap at t+e compares with the shrunken z(t+e)).
    const std::vector<PrincipleId> base = {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel};
    if (base != stronger && base != problem.premises) candidates.emplace_back(base, std::vector<Template>{});
    Template envelope{Template::braking_envelope, problem.parameters[ParameterId::beta]};
    envelope.b_is_beta = std::find(problem.ranged.begin(), problem.ranged.end(), ParameterId::beta) != problem.ranged.end();
    for (const Template& t : {Template{Template::time_gap, Rational(0)}, Template{Template::stopping_distance, Rational(0)}, envelope,
                              Template{Template::closing, Rational(0)}})
      candidates.emplace_back(stronger, std::vector<Template>{t});
    // A Gipps-type step v(t+e) <= -beta r + sqrt((beta r)^2 + 2 beta c + ...)
    // lands in c >= v (r - e) + v^2/(2 beta) from anywhere it is defined,
    // its reaction time r less the step it then closes (docs/all-time.md):
    // that set is entered after one step, though the initial set (the
    // equilibrium line, far closer than its safe stopping distance) need
    // not lie in it.
    // The set depends on e: for one step e only.
    const Range& e = problem.domain[vi(Var::e)];
    if (!problem.gap_from && e.lo == e.hi) {
      // Gipps plans with tau_1, the simplified model with tau'; a custom
      // model may be written either way.
      std::vector<ParameterId> reactions = {ParameterId::tau_reaction};
      if (problem.model == ModelId::gipps) reactions = {ParameterId::tau_1};
      if (problem.model == ModelId::custom) reactions = {ParameterId::tau_1, ParameterId::tau_reaction};
      for (ParameterId id : reactions) {
        Template t{Template::stopping_distance, Rational(0)};
        t.reaction_of = id;
        candidates.emplace_back(stronger, std::vector<Template>{t}, 1);
      }
    }
  }
  // Unbounded in v and z: a trajectory that collides (BDA-Newell from v = 30
  // m/s) leaves every bounded domain, yet no model here exceeds mu from below
  // it, and some principles hold at every state (acc-ctg never travels
  // backward). So also the whole plane and the half-plane v <= mu, for any
  // initial set, the principle asked on the set's conditions alone, not its
  // one-step premises (docs/all-time.md, "Unbounded invariants").
  if (!problem.gap_from) {
    Unbounded everywhere;
    for (Var x : {Var::v, Var::z}) everywhere.below[static_cast<std::size_t>(vi(x))] = everywhere.above[static_cast<std::size_t>(vi(x))] = true;
    candidates.emplace_back(std::vector<PrincipleId>{PrincipleId::speed_limit}, std::vector<Template>{}, 0, everywhere);
    candidates.emplace_back(std::vector<PrincipleId>{}, std::vector<Template>{}, 0, everywhere);
  }
  // Failing questions fail fast (a counterexample), so a capped budget
  // keeps an undecidable one from delaying the trace search.
  CertifyBudget capped = budget;
  capped.max_boxes = std::min<std::uint64_t>(budget.max_boxes, options.invariant_boxes);
  if (options.invariant_seconds > 0 && (capped.time_limit <= 0 || capped.time_limit > options.invariant_seconds))
    capped.time_limit = options.invariant_seconds;
  // One candidate: its questions in turn; true when all are proved (then
  // `out` holds the proof).
  auto try_invariant = [&](const Candidate& candidate) {
    if (out_of_time()) {
      out.notes.push_back("the time limit ran out before every invariant was tried");
      return false;
    }
    if (deadline != Clock::time_point::max())
      capped.time_limit = std::min(capped.time_limit > 0 ? capped.time_limit : 1e18, seconds_left());
    const auto& templates = candidate.templates;
    std::string failure;
    auto certified = [&](const CertifyProblem& q, CertifyResult& r) {
      // A core's questions follow a level set round the stop (docs/all-time.md,
      // "A core round the stop"): a budget of their own.
      CertifyBudget b = capped;
      if (candidate.core) b.max_boxes = std::min<std::uint64_t>(budget.max_boxes, options.core_boxes);
      r = certify(q, b);
      out.boxes += r.stats.boxes;
      if (r.counterexample) {
        const Counterexample& cx = *r.counterexample;
        std::vector<Rational> values;
        for (std::size_t k = 0; k < q.ranged.size(); ++k) values.push_back(cx.point[static_cast<std::size_t>(first_parameter_var) + k]);
        const CertifyProblem at = at_parameter_point(q, values);
        const Rational z = q.equilibrium_line ? at.parameters[ParameterId::zeta] +
                                                    at.parameters[ParameterId::tau] * cx.point[vi(Var::v)]
                                              : spacing_at(q, cx.point);
        failure = ": " + cx.obligation + " fails at " + point_text(q, at) + "v = " + to_exact_string(cx.point[vi(Var::v)]) +
                  ", z = " + to_exact_string(z);
      } else if (r.verdict == Verdict::inconclusive) {
        failure = ": undecided within the budget";
      }
      return r.verdict == Verdict::certified;
    };
    std::string why;
    bool holds = true;
    std::vector<CertifyResult> proofs;
    for (const InvariantQuestion& q :
         invariant_questions(problem, initial, candidate.premises, templates, candidate.reached_after, candidate.relaxed,
                             candidate.core)) {
      CertifyResult r;
      holds = certified(q.problem, r);
      proofs.push_back(std::move(r));
      if (!holds) {
        const std::string role = q.role;
        const bool undecided = proofs.back().verdict == Verdict::inconclusive;
        why = role == "initial"      ? (undecided ? "the initial set is not proved inside it" : "the initial set is not inside it")
              : role == "first-step" ? (undecided ? "the principle is not proved on the first step" : "the principle fails on the first step")
              : role == "entry"      ? (undecided ? "one step from the initial set is not proved to land in it"
                                                  : "one step from the initial set does not land in it")
              : role == "inductive" ? (undecided ? "it is not proved inductive" : "it is not inductive")
              : role == "core-inductive" ? (undecided ? "its core is not proved inductive" : "its core is not inductive")
              : role == "core-principle" ? (undecided ? "the principle is not proved one step ahead on its core"
                                                      : "the principle does not hold one step ahead on its core")
              : undecided           ? "the principle is not proved one step ahead on it"
                                    : "the principle does not hold one step ahead on it";
        break;
      }
    }
    std::string name;
    for (PrincipleId id : candidate.premises) name += std::string(name.empty() ? "" : " and ") + principle_info(id).premise_form;
    if (name.empty()) name = "the domain";
    for (const auto& t : templates) name += " and " + to_string(t);
    if (candidate.reached_after) name += ", entered after one step";
    if (candidate.relaxed.any()) name += ", unbounded in v and z";
    if (candidate.core) name += ", or " + to_string(*candidate.core);
    if (holds) {
      out.verdict = Verdict::certified;
      out.method = "inductive invariant";
      out.templates = templates;
      out.invariant_premises = candidate.premises;
      out.reached_after = candidate.reached_after;
      out.relaxed = candidate.relaxed;
      out.core = candidate.core;
      out.proofs = std::move(proofs);
      out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
      return true;
    }
    out.notes.push_back("invariant (" + name + "): " + why + failure);
    return false;
  };
  for (const auto& candidate : candidates)
    if (try_invariant(candidate)) return out;

  auto finish = [&](Verdict v, const char* method) {
    out.verdict = v;
    out.method = method;
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  };
  auto range_note = [](const Range& r) { return "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]"; };
  auto grid_note = [](const GridResult& g) {
    std::string why = g.note;
    if (why.empty() && !g.uncovered.empty()) why = "part of the initial set lies outside the largest invariant union";
    return std::to_string(g.invariant.size()) + " of " + std::to_string(g.leaves) + " cells invariant; " + why;
  };
  // Over a ranging jam spacing z is a gap, which a grid's cells cannot be;
  // a grid's region is bounded, where a domain with open ends is not.
  const bool griddable = !problem.gap_from && !problem.unbounded.any();
  if (problem.gap_from && (options.region_grid || options.tail_grid))
    out.notes.push_back("grid invariants are not tried over a ranging jam spacing assumed as a premise");
  if (problem.unbounded.any() && (options.region_grid || options.tail_grid))
    out.notes.push_back("grid invariants are not tried over a domain with open ends");
  // 1b. A grid invariant over the region the spec gives (over a parameter
  // box, every cell proved for every value in it).
  if (options.region_grid && griddable) {
    GridTarget target;
    target.kind = initial.kind == InitialKind::box           ? GridTarget::box
                  : initial.kind == InitialKind::equilibrium ? GridTarget::equilibrium
                                                             : GridTarget::premises;
    target.v = initial.v, target.z = initial.z;
    target.leader = initial_leader(initial);
    GridOptions g = *options.region_grid;
    g.progress = options.progress;
    if (deadline != Clock::time_point::max()) g.seconds = std::min(g.seconds > 0 ? g.seconds : 1e18, seconds_left());
    GridResult r = grid_invariant(problem, options.grid_v ? *options.grid_v : problem.domain[vi(Var::v)],
                                  options.grid_z ? *options.grid_z : problem.domain[vi(Var::z)], target, g);
    if (r.verdict == Verdict::certified) {
      out.grid = std::move(r);
      return finish(Verdict::certified, "grid invariant");
    }
    out.notes.push_back("grid invariant over v in " + range_note(r.v) + ", z in " + range_note(r.z) + ": " + grid_note(r));
  }

  // 2. A trace that violates it, to the horizon.
  const std::vector<Start> all_starts = starts(trace_problems.front(), initial, options.grid);
  if (!out_of_time() && search_traces(options, true)) return out;
  if (out_of_time()) {
    char limit[32];
    std::snprintf(limit, sizeof limit, "%.3g", budget.time_limit);
    out.notes.push_back(std::string("the time limit ran out (") + limit +
                        " s for the search for all time: the principle's limit less what one step took)");
    out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
    return out;
  }

  // 3. One initial state, one step and a deterministic leader: a trace
  // whose every step is proved, into a grid invariant around its end.
  const auto own_form = premise_condition(problem.principle, problem::params_over_box<RationalInterval>(problem),
                                          State<RationalInterval>{RationalInterval(initial.v.lo), RationalInterval(initial.z.lo),
                                                                  RationalInterval(all_starts.empty() ? Rational(0) : all_starts[0].v_leader)});
  // Under a range of dawdling the lead-in must hold for every sequence in
  // it: one trace with the range at every step, in boxes.
  if (disturbed && dawdling.lo != dawdling.hi && options.tail_grid && problem.ranged.empty() && all_starts.size() == 1 && steps.size() == 1 && last &&
      last->end == TraceEnd::clean && last->proved)
    last = run_trace<FastInterval>(problem, all_starts[0], steps[0], leader, options, all_inputs, deadline);
  // Over a parameter box the traces above were at points of it; the
  // lead-in must hold for every value: one trace over the box.
  if (!problem.ranged.empty()) {
    last.reset();
    if (options.tail_grid && griddable && initial.kind == InitialKind::box && all_starts.size() == 1 && steps.size() == 1 &&
        problem.leader.kind != LeaderClass::bounded && !out_of_time())
      last = trace_over_box(problem, all_starts[0], steps[0], leader, options, all_inputs, disturbed && dawdling.lo != dawdling.hi,
                            deadline, out);
  }
  if (options.tail_grid && griddable && initial.kind == InitialKind::box && all_starts.size() == 1 && steps.size() == 1 &&
      problem.leader.kind != LeaderClass::bounded && last && last->end == TraceEnd::clean && last->proved &&
      (!own_form || certainly(own_form->holds()))) {
    LeadIn lead;
    lead.v0 = all_starts[0].v, lead.z0 = all_starts[0].z, lead.v_leader0 = all_starts[0].v_leader;
    lead.e = steps[0];
    lead.steps = last->steps;
    lead.arithmetic = last->arithmetic;
    lead.v_end = last->v_end, lead.z_end = last->z_end;
    GridTarget target;
    target.kind = GridTarget::box;
    target.v = {rational_from_double(lead.v_end.lo), rational_from_double(lead.v_end.hi)};
    target.z = {rational_from_double(lead.z_end.lo), rational_from_double(lead.z_end.hi)};
    // The leader's speed at the trace's end: its class steps it alone.
    if (problem.leader.kind != LeaderClass::stationary) {
      Rational l = lead.v_leader0;
      if (problem.leader.kind == LeaderClass::braking) {
        l = l - Rational(static_cast<long>(lead.steps)) * lead.e * problem.leader.decel;
        if (l < Rational(0)) l = Rational(0);
      }
      target.leader = Range{l, l};
    }
    // Regions centred on the end, on a 1/64 lattice, growing.
    const Rational cv = Rational(static_cast<long>(std::floor(lead.v_end.mid() * 64)), 64L);
    const Rational cz = Rational(static_cast<long>(std::floor(lead.z_end.mid() * 64)), 64L);
    for (const Rational& r : {Rational(1, 4), Rational(1), Rational(4)}) {
      if (out_of_time()) {
        out.notes.push_back("the time limit ran out before a grid within " + to_exact_string(r) + " of the trace's end");
        break;
      }
      GridOptions g = options.tail_grid_options;
      g.progress = options.progress;
      if (options.invariant_seconds > 0) g.seconds = options.invariant_seconds;
      if (deadline != Clock::time_point::max()) g.seconds = std::min(g.seconds > 0 ? g.seconds : 1e18, seconds_left());
      GridResult res = grid_invariant(problem, {cv - r, cv + r}, {cz - r, cz + r}, target, g);
      if (res.verdict == Verdict::certified) {
        out.grid = std::move(res);
        out.lead_in = lead;
        return finish(Verdict::certified, "trace into a grid invariant");
      }
      out.notes.push_back("grid invariant within " + to_exact_string(r) + " of the trace's end: " + grid_note(res));
    }
  }
  // 4. An equilibrium line behind a stationary leader: a grid invariant
  // around where the traces settle, holding a target box T, and tubes into
  // it: each the trajectories from a segment of the line, enclosed at once
  // by the QR method until its box lies in T, every step's obligations
  // proved over the enclosure; a tube that is lost is halved.
  if (options.tail_grid && griddable && initial.kind == InitialKind::equilibrium && problem.ranged.empty() &&
      steps.size() == 1 && e.lo == e.hi && problem.leader.kind == LeaderClass::stationary &&
      (!disturbed || dawdling.lo == dawdling.hi) &&
      last && last->end == TraceEnd::clean && last->proved && !out_of_time()) {
    if (auto found = tubes_into_grid(problem, initial, steps[0], leader, options, runs.front().inputs, *last, deadline, out)) {
      out.grid = std::move(found->first);
      out.tubes = std::move(found->second);
      return finish(Verdict::certified, "traces into a grid invariant");
    }
  }
  // 5. The IDM behind a stopped car: its desired gap scaled by k outside an
  // energy level set round the stop, the level set inside (docs/all-time.md,
  // "A core round the stop"). Last, as its questions follow the level set's
  // whole edge: over a parameter box the traces above cannot follow the
  // trajectories, which this set holds at once.
  if ((problem.model == ModelId::idm || problem.model == ModelId::idm_2013) && initial.kind != InitialKind::premises &&
      !problem.gap_from && problem.leader.kind == LeaderClass::stationary && !problem.unbounded.any())
    for (auto& [gap, core] : desired_gap_candidates(problem))
      if (try_invariant(Candidate(std::vector<PrincipleId>{PrincipleId::minimum_jam_spacing, PrincipleId::forward_travel},
                                  std::vector<Template>{gap}, 0, Unbounded{}, core)))
        return out;
  out.notes.push_back("no violation on " + std::to_string(out.traces) + " traces from the initial set" +
                      (problem.ranged.empty() ? "" : " at " + std::to_string(trace_problems.size()) + " parameter points"));
  out.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return out;
}

}  // namespace cfcert
