#pragma once
// Lead-vehicle problems: one follower behind a scripted leader, stepped with
// the symplectic scheme on a chosen number type.
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "cfcert/model/models.hpp"
#include "cfcert/number/bounds.hpp"
#include "cfcert/number/rational.hpp"

namespace cfcert {

enum class LeaderKind {
  stationary,  // v_L = 0 throughout
  constant,    // v_L = speed throughout
  braking,     // v_L starts at speed and brakes at decel to a stop
  bounded,     // certify only: any leader within speed and acceleration bounds
  trajectory,  // simulate only: positions and speeds given at every step (a recorded or SUMO leader)
};
const char* to_string(LeaderKind k);

struct LeaderScript {
  LeaderKind kind = LeaderKind::stationary;
  Rational speed{0};  // initial leader speed, m/s
  Rational decel{0};  // leader deceleration while braking, m/s^2
  bool speed_given = false;  // was speed set (certify: else v_L ranges over [0, mu])
  // A bounded leader (certify): v_L in [0, max_speed], changing by at most
  // e max_accel up and e max_decel down per step (m/s, m/s^2).
  std::optional<Rational> max_speed, max_accel, max_decel;
  // A trajectory leader (simulate): its front position X_L (m) and speed
  // (m/s) at t = k e for k = 0, 1, ..., read from `file` (docs/spec.md).
  struct Sample {
    Rational t, x, v;
  };
  std::vector<Sample> trajectory;
  std::string file;  // as the spec wrote it
};

// interval: boxes of outward-rounded doubles; qr: the same, kept by
// Lohner's QR method (engine/enclosure.hpp), for long runs round a stable
// spiral where boxes grow; exact: rational intervals.
enum class Arithmetic { double_precision, interval, qr, exact };
const char* to_string(Arithmetic a);

struct SimulationSetup {
  ModelId model = ModelId::newell;
  ParameterSet parameters;
  Rational dt{1, 1000};       // time step e, s
  Rational duration{125};     // simulated time T, s
  Rational v0{0};             // follower's initial speed, m/s
  Rational z0{2500};          // initial spacing, m
  LeaderScript leader;
  Rational dawdle{0};         // Krauss's dawdling eta in [0, 1]
  // From its step on, each change sets the dawdling (a concrete sequence
  // of disturbances, as a for-all-time violation reports it); in step order.
  struct DawdleChange {
    std::uint64_t step = 0;
    Rational dawdle{0};
  };
  std::vector<DawdleChange> dawdle_changes;
  Rational stop_speed{1, 100};  // speed counted as stopped, m/s
};

// The dawdling of step k (the transition k -> k + 1) of a setup.
Rational dawdle_at(const SimulationSetup& setup, std::uint64_t k);
// "0 throughout", or "0, 1 from step 15, 0 from step 16".
std::string dawdle_sequence_text(const SimulationSetup& setup);

// One step of a trace: the state at time t and the acceleration chosen at t.
// For Interval and exact runs, lo/hi enclose the value; for double runs
// lo == hi.
struct TraceRow {
  std::uint64_t step;
  double t;          // s
  Bounds v, z, v_leader, a;  // m/s, m, m/s, m/s^2
  PhaseSet phases;
  bool final_row;    // the state after the last step (no acceleration)
  bool undefined;    // final_row where the model is (possibly) undefined
};

// Figures of a run, from representative values (midpoints for enclosures).
struct SimulationSummary {
  std::uint64_t steps = 0;
  bool completed = true;  // false when the model was (possibly) undefined
  std::optional<std::uint64_t> undefined_step;
  double undefined_time = 0;
  DomainIssue undefined_issue = DomainIssue::none;
  bool undefined_certain = false;  // certainly undefined, not just possibly
  // Stopped at undefined_step because the state's enclosure reached past
  // |v| <= 1e4 m/s, |z| <= 1e7 m (a discrete-time blow-up, whose exact
  // numbers would grow without bound); the model itself was defined.
  // undefined_certain then says whether the whole enclosure left them.
  bool diverged = false;
  // Stopped at undefined_step because double arithmetic gave a next speed
  // that is not a finite number (0 * exp(1000) is NaN in doubles, though the
  // model is defined there): intervals or exact arithmetic evaluate it.
  bool overflowed = false;

  double peak_speed = 0, peak_speed_time = 0;
  double min_speed = 0, min_speed_time = 0;
  double min_spacing = 0, min_spacing_time = 0;
  double max_accel = 0;  // largest acceleration, m/s^2 (0 if none positive)
  double max_decel = 0;  // largest deceleration as a positive number, m/s^2
  double max_decel_time = 0;
  // The largest |jerk| = |a(t) - a(t-e)| / e, m/s^3, and the t of the
  // later acceleration (0 with fewer than two accelerations).
  double max_jerk = 0, max_jerk_time = 0;

  // First step with a < 0.
  std::optional<double> braking_onset_time, braking_onset_spacing, braking_onset_speed;
  std::optional<double> safe_stopping_spacing_at_onset;  // zeta + B(v), m
  // First time at or after braking onset with v <= stop_speed.
  std::optional<double> stop_time, stop_spacing, stopping_distance, time_to_stop;

  std::optional<double> backward_travel_time;            // first v < 0
  std::optional<double> comfort_spacing_violation_time;  // first z < zeta
  std::optional<double> minimum_spacing_violation_time;  // first z < zeta'

  double final_time = 0, final_speed = 0, final_spacing = 0;
  double max_width_speed = 0, max_width_spacing = 0;  // enclosure widths (0 for double)
  // The first time an enclosure of v or z was wider than 1e-6 (m/s, m):
  // figures from then on are midpoints of wide enclosures.
  std::optional<double> wide_time;
};

struct SimulationCallbacks {
  std::function<void(const TraceRow&)> row;                 // optional
  std::function<void(std::uint64_t, std::uint64_t)> progress;  // (done, total), optional
};

// Runs the setup for floor(duration / dt) steps, or until the model is
// (possibly) undefined at the current state. Throws std::invalid_argument
// if dt <= 0 or duration < 0.
SimulationSummary simulate(const SimulationSetup& setup, Arithmetic arithmetic,
                           const SimulationCallbacks& callbacks = {});

}  // namespace cfcert
