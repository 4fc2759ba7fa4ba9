#include "cfcert/engine/simulate.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <type_traits>

#include "cfcert/engine/enclosure.hpp"

namespace cfcert {

const char* to_string(LeaderKind k) {
  switch (k) {
    case LeaderKind::stationary: return "stationary";
    case LeaderKind::constant: return "constant";
    case LeaderKind::braking: return "braking";
    case LeaderKind::bounded: return "bounded";
    case LeaderKind::trajectory: return "trajectory";
  }
  return "?";
}

const char* to_string(Arithmetic a) {
  switch (a) {
    case Arithmetic::double_precision: return "double";
    case Arithmetic::interval: return "interval";
    case Arithmetic::qr: return "qr";
    case Arithmetic::exact: return "exact";
  }
  return "?";
}

namespace {

template <class N> Bounds bounds_of(const N& x) { return {num::lower(x), num::upper(x)}; }

// t = k e, s, as the double nearest the exact k e where e = p/q has small
// integers (k p / q in doubles is then one rounding: 124999 * 0.001 reads
// 124.999, not 124.99900000000001); k times the double e otherwise.
class StepTime {
 public:
  explicit StepTime(const Rational& e) : e_(to_nearest_double(e)) {
    const CGAL::Gmpz limit(1L << 40);
    if (CGAL::Gmpz(0) < e.numerator() && e.numerator() < limit && e.denominator() < limit) {
      p_ = CGAL::to_double(e.numerator()), q_ = CGAL::to_double(e.denominator());
      exact_ = true;
    }
  }
  double operator()(std::uint64_t k) const {
    if (exact_ && static_cast<double>(k) * p_ < 9007199254740992.0) return static_cast<double>(k) * p_ / q_;
    return static_cast<double>(k) * e_;
  }

 private:
  double e_, p_ = 0, q_ = 1;
  bool exact_ = false;
};

// Streaming figures of a trace.
class SummaryBuilder {
 public:
  SummaryBuilder(const ParameterSet& p, const Rational& stop_speed, const Rational& e)
      : time_of_(e),
        zeta_(to_nearest_double(p[ParameterId::zeta])),
        zeta_min_(to_nearest_double(p[ParameterId::zeta_min])),
        tau_reaction_(to_nearest_double(p[ParameterId::tau_reaction])),
        beta_(to_nearest_double(p[ParameterId::beta])),
        stop_speed_(to_nearest_double(stop_speed)) {}

  // A state at time t; position X of the follower (m).
  void state(std::uint64_t k, double t, const Bounds& v, const Bounds& z, double position) {
    const double vm = v.mid(), zm = z.mid();
    if (first_) {
      s_.peak_speed = s_.min_speed = vm;
      s_.min_spacing = zm;
      first_ = false;
    }
    if (vm > s_.peak_speed) { s_.peak_speed = vm; s_.peak_speed_time = t; }
    if (vm < s_.min_speed) { s_.min_speed = vm; s_.min_speed_time = t; }
    if (zm < s_.min_spacing) { s_.min_spacing = zm; s_.min_spacing_time = t; }
    if (vm < 0 && !s_.backward_travel_time) s_.backward_travel_time = t;
    if (zm < zeta_ && !s_.comfort_spacing_violation_time) s_.comfort_spacing_violation_time = t;
    if (zm < zeta_min_ && !s_.minimum_spacing_violation_time) s_.minimum_spacing_violation_time = t;
    if (s_.braking_onset_time && !s_.stop_time && vm <= stop_speed_) {
      s_.stop_time = t;
      s_.stop_spacing = zm;
      s_.stopping_distance = position - onset_position_;
      s_.time_to_stop = time_of_(k - onset_step_);  // one rounding, as every time
    }
    if (!s_.wide_time && (v.hi - v.lo > 1e-6 || z.hi - z.lo > 1e-6)) s_.wide_time = t;
    s_.max_width_speed = std::max(s_.max_width_speed, v.hi - v.lo);
    s_.max_width_spacing = std::max(s_.max_width_spacing, z.hi - z.lo);
    s_.final_time = t;
    s_.final_speed = vm;
    s_.final_spacing = zm;
  }

  // The acceleration chosen at the state just recorded.
  void acceleration(std::uint64_t k, double t, const Bounds& v, const Bounds& z, const Bounds& a, double position) {
    const double am = a.mid();
    if (have_previous_) {
      const double jerk = std::abs(am - previous_a_) / (t - previous_t_);
      if (jerk > s_.max_jerk) { s_.max_jerk = jerk; s_.max_jerk_time = t; }
    }
    have_previous_ = true, previous_a_ = am, previous_t_ = t;
    if (am > s_.max_accel) s_.max_accel = am;
    if (-am > s_.max_decel) { s_.max_decel = -am; s_.max_decel_time = t; }
    if (am < 0 && !s_.braking_onset_time) {
      const double vm = v.mid();
      s_.braking_onset_time = t;
      s_.braking_onset_spacing = z.mid();
      s_.braking_onset_speed = vm;
      s_.safe_stopping_spacing_at_onset = zeta_ + vm * tau_reaction_ + vm * vm / (2 * beta_);
      onset_position_ = position;
      onset_step_ = k;
    }
  }

  SimulationSummary& summary() { return s_; }

 private:
  StepTime time_of_;
  double zeta_, zeta_min_, tau_reaction_, beta_, stop_speed_;
  double onset_position_ = 0;
  std::uint64_t onset_step_ = 0;
  bool first_ = true;
  bool have_previous_ = false;  // an acceleration before this one
  double previous_a_ = 0, previous_t_ = 0;
  SimulationSummary s_;
};

// Exact runs keep their numbers exact up to this size (bits); past it the
// ends are rounded outward, so the run stays a rigorous enclosure.
constexpr std::size_t exact_max_bits = 4096;
constexpr unsigned exact_keep_bits = 256;

template <class N> N keep_bounded(const N& x) {
  if constexpr (std::is_same_v<N, RationalInterval>) return x.bounded(exact_max_bits, exact_keep_bits);
  else return x;
}

// With `from` (N = Interval), the states are that enclosure's instead of
// being stepped here (its first box is the lifted start, as here); past
// its end at rest, they stay in its last box.

template <class N>
SimulationSummary run(const SimulationSetup& setup, const SimulationCallbacks& cb, const EnclosedTrace* from = nullptr) {
  const Params<N> p = lift_params<N>(setup.parameters);
  const N e = num::lift<N>(setup.dt);
  N dawdle = num::lift<N>(setup.dawdle);
  std::size_t next_change = 0;  // of setup.dawdle_changes
  const N leader_decel_step = num::lift<N>(setup.leader.decel * setup.dt);
  const StepTime time_of(setup.dt);
  const auto& recorded = setup.leader.trajectory;
  const bool by_trajectory = setup.leader.kind == LeaderKind::trajectory;
  auto total = static_cast<std::uint64_t>(floor_to_long(setup.duration / setup.dt));
  if (by_trajectory) total = std::min<std::uint64_t>(total, recorded.empty() ? 0 : recorded.size() - 1);

  N v = num::lift<N>(setup.v0), z = num::lift<N>(setup.z0);
  const N v_leader_start = setup.leader.kind == LeaderKind::stationary ? N(0)
                           : by_trajectory ? num::lift<N>(recorded.front().v)
                                           : num::lift<N>(setup.leader.speed);
  N v_leader = v_leader_start;
  N position(0);  // follower's X, m, from its start

  SummaryBuilder summary(setup.parameters, setup.stop_speed, setup.dt);
  std::uint64_t k = 0;
  for (; k < total; ++k) {
    const double t = time_of(k);
    summary.state(k, t, bounds_of(v), bounds_of(z), num::approx(position));
    const State<N> s{v, z, v_leader};
    while (next_change < setup.dawdle_changes.size() && setup.dawdle_changes[next_change].step <= k)
      dawdle = num::lift<N>(setup.dawdle_changes[next_change++].dawdle);
    const Update<N> u = evaluate(setup.model, p, s, e, dawdle);
    if constexpr (std::is_same_v<N, double>) {
      if (certainly(u.defined) && !std::isfinite(u.v_next)) {
        auto& out = summary.summary();
        out.completed = false;
        out.overflowed = true;
        out.undefined_step = k;
        out.undefined_time = t;
        if (cb.row) {
          const Bounds none{0, 0};
          cb.row(TraceRow{k, t, bounds_of(v), bounds_of(z), bounds_of(v_leader), none, PhaseSet{}, true, true});
        }
        break;
      }
    }
    // The enclosure stopped here (the model possibly undefined on its box).
    const bool enclosure_ends = from && k + 1 >= from->states.size() &&
                                (from->end == EnclosureEnd::lost || from->end == EnclosureEnd::undefined);
    if (!certainly(u.defined) || enclosure_ends) {
      auto& out = summary.summary();
      out.completed = false;
      out.undefined_step = k;
      out.undefined_time = t;
      out.undefined_issue = u.issue;
      out.undefined_certain = certainly_not(u.defined);
      if (cb.row) {
        const Bounds none{0, 0};
        cb.row(TraceRow{k, t, bounds_of(v), bounds_of(z), bounds_of(v_leader), none, PhaseSet{}, true, true});
      }
      break;
    }
    const N a = (u.v_next - v) / e;
    summary.acceleration(k, t, bounds_of(v), bounds_of(z), bounds_of(a), num::approx(position));
    if (cb.row)
      cb.row(TraceRow{k, t, bounds_of(v), bounds_of(z), bounds_of(v_leader), bounds_of(a), u.phases, false, false});
    // The leader's next speed (braking: from its start, so rounding does
    // not accumulate), then the symplectic update of the spacing.
    N v_leader_next = v_leader;
    if (setup.leader.kind == LeaderKind::braking)
      v_leader_next = num::max(N(0), v_leader_start - num::from_count<N>(static_cast<long>(k + 1)) * leader_decel_step);
    position = keep_bounded(position + e * u.v_next);
    if (by_trajectory) {
      // The spacing from the recorded positions, so that the leader's
      // rounding in the record does not accumulate.
      v_leader_next = num::lift<N>(recorded[k + 1].v);
      z = keep_bounded(num::lift<N>(recorded[k + 1].x - recorded.front().x) + num::lift<N>(setup.z0) - position);
    } else {
      z = keep_bounded(z + e * (v_leader_next - u.v_next));
    }
    v = keep_bounded(u.v_next);
    v_leader = v_leader_next;
    if (cb.progress && (k & 0xFFFF) == 0) cb.progress(k, total);
    if constexpr (std::is_same_v<N, Interval>)
      if (from) {  // the enclosure's next box instead (at rest: its last, which holds every later state)
        const auto& box = from->states[std::min<std::size_t>(k + 1, from->states.size() - 1)];
        v = box[0], z = box[1], v_leader = box[2];
      }
    if (num::upper(v) > 1e4 || num::lower(v) < -1e4 || num::upper(z) > 1e7 || num::lower(z) < -1e7) {
      auto& out = summary.summary();
      out.completed = false;
      out.diverged = true;
      // Certain only when the whole enclosure left the bounds, not when it
      // merely grew past them.
      out.undefined_certain =
          num::lower(v) > 1e4 || num::upper(v) < -1e4 || num::lower(z) > 1e7 || num::upper(z) < -1e7;
      out.undefined_step = k + 1;
      out.undefined_time = time_of(k + 1);
      ++k;
      break;
    }
  }
  auto& out = summary.summary();
  if (out.completed) {
    const double t = time_of(k);
    summary.state(k, t, bounds_of(v), bounds_of(z), num::approx(position));
    if (cb.row) {
      const Bounds none{0, 0};
      cb.row(TraceRow{k, t, bounds_of(v), bounds_of(z), bounds_of(v_leader), none, PhaseSet{}, true, false});
    }
  }
  out.steps = k;
  if (cb.progress) cb.progress(k, total);
  return out;
}

}  // namespace

Rational dawdle_at(const SimulationSetup& setup, std::uint64_t k) {
  Rational d = setup.dawdle;
  for (const auto& c : setup.dawdle_changes)
    if (c.step <= k) d = c.dawdle;
  return d;
}

std::string dawdle_sequence_text(const SimulationSetup& setup) {
  std::string out = to_exact_string(setup.dawdle);
  if (setup.dawdle_changes.empty()) return out + " throughout";
  for (const auto& c : setup.dawdle_changes) out += ", " + to_exact_string(c.dawdle) + " from step " + std::to_string(c.step);
  return out;
}

SimulationSummary simulate(const SimulationSetup& setup, Arithmetic arithmetic,
                           const SimulationCallbacks& callbacks) {
  if (!(Rational(0) < setup.dt)) throw std::invalid_argument("simulate: dt must be positive");
  if (setup.duration < Rational(0)) throw std::invalid_argument("simulate: duration must be >= 0");
  switch (arithmetic) {
    case Arithmetic::double_precision: return run<double>(setup, callbacks);
    case Arithmetic::interval: return run<Interval>(setup, callbacks);
    case Arithmetic::qr: {
      if (setup.leader.kind == LeaderKind::trajectory)
        throw std::invalid_argument("simulate: qr arithmetic takes a scripted leader, not a trajectory");
      if (!setup.dawdle_changes.empty())
        throw std::invalid_argument("simulate: qr arithmetic takes one dawdling value, not a sequence");
      const auto total = static_cast<std::uint64_t>(floor_to_long(setup.duration / setup.dt));
      const EnclosedTrace q =
          enclose_trajectory(setup.model, setup.parameters, setup.v0, setup.z0, setup.leader.speed, setup.dt,
                             setup.leader, total, std::chrono::steady_clock::time_point::max(), setup.dawdle);
      return run<Interval>(setup, callbacks, &q);
    }
    case Arithmetic::exact: return run<RationalInterval>(setup, callbacks);
  }
  throw std::logic_error("simulate: unknown arithmetic");
}

}  // namespace cfcert
