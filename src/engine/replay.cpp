#include "cfcert/engine/replay.hpp"

#include <optional>
#include <stdexcept>

#include "cfcert/engine/enclosure.hpp"

namespace cfcert {

namespace {

struct StateBox {
  Interval v, z, v_leader;
};

// The enclosure of the state at `step` in one arithmetic, if the run gets there.
std::optional<StateBox> state_at(const TraceReplay& r, Arithmetic arithmetic) {
  SimulationSetup setup = r.setup;
  setup.duration = Rational(static_cast<long>(r.step + 1)) * setup.dt;
  std::optional<StateBox> out;
  SimulationCallbacks cb;
  cb.row = [&](const TraceRow& row) {
    if (row.step == r.step)
      out = StateBox{Interval(row.v.lo, row.v.hi), Interval(row.z.lo, row.z.hi), Interval(row.v_leader.lo, row.v_leader.hi)};
  };
  try {
    simulate(setup, arithmetic, cb);
  } catch (const std::invalid_argument&) {
    return std::nullopt;  // not this arithmetic (qr takes one dawdling value)
  }
  return out;
}

}  // namespace

TraceReplayOutcome replay_trace_violation(const TraceReplay& r) {
  bool known = r.obligation == "defined" && r.principle == PrincipleId::well_defined;
  for (const auto& o : obligations(r.principle, lift_params<Interval>(r.setup.parameters), Transition<Interval>{}, r.options))
    known = known || r.obligation == o.name;
  if (!known) throw std::invalid_argument("the principle has no obligation " + r.obligation);
  TraceReplayOutcome out;
  out.why = "no enclosure of the run reached step " + std::to_string(r.step);
  const bool two = is_two_step(r.principle);
  const Params<Interval> p = lift_params<Interval>(r.setup.parameters);
  const Interval e = num::lift<Interval>(r.setup.dt);
  const Rational& dt = r.setup.dt;
  const LeaderScript& l = r.setup.leader;
  const Rational& vl0 = r.setup.leader.speed;
  for (Arithmetic a : {Arithmetic::interval, Arithmetic::qr, Arithmetic::exact}) {
    const std::optional<StateBox> s = state_at(r, a);
    if (!s) continue;
    out.arithmetic = to_string(a);
    const State<Interval> now{s->v, s->z, l.kind == LeaderKind::stationary ? Interval(0) : s->v_leader};
    const Update<Interval> u = evaluate(r.setup.model, p, now, e, num::lift<Interval>(dawdle_at(r.setup, r.step)));
    if (r.obligation == "defined") {
      if (certainly_not(u.defined)) return out.confirmed = true, out.why.clear(), out;
      out.why = "the update is not certainly undefined at step " + std::to_string(r.step);
      continue;
    }
    if (!certainly(u.defined)) {
      out.why = "the update is not certainly defined at step " + std::to_string(r.step);
      continue;
    }
    Transition<Interval> t{now, e, u.v_next, scripted_leader_speed<Interval>(l, vl0, r.step, dt)};
    if (two) {
      const Update<Interval> u2 =
          evaluate(r.setup.model, p, t.next_state(), e, num::lift<Interval>(dawdle_at(r.setup, r.step + 1)));
      if (!certainly(u2.defined)) {
        out.why = "the second update is not certainly defined at step " + std::to_string(r.step);
        continue;
      }
      t.v_next2 = u2.v_next;
      t.v_leader_next2 = scripted_leader_speed<Interval>(l, vl0, r.step + 1, dt);
    }
    for (const auto& o : obligations(r.principle, p, t, r.options)) {
      if (r.obligation != o.name) continue;
      Tri premises(true);
      for (const auto& c : o.premises) premises = premises & c.holds();
      const auto sides = formula_sides(o);
      out.lhs = {sides.left.inf(), sides.left.sup()};
      out.rhs = {sides.right.inf(), sides.right.sup()};
      out.relation = sides.relation;
      if (certainly(premises) && certainly_not(o.conclusion.holds())) {
        out.confirmed = true;
        out.why.clear();
        return out;
      }
      out.why = certainly(premises) ? "the obligation does not certainly fail at step " + std::to_string(r.step)
                                    : "the obligation's premises do not certainly hold at step " + std::to_string(r.step);
    }
  }
  return out;
}

}  // namespace cfcert
