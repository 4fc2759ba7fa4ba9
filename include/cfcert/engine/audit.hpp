#pragma once
// Auditing recorded trajectories (SUMO's FCD output, or a CSV of recorded
// data) against the principles, in their observational form: what the
// data shows at each output step, not what a model would do (docs/sumo.md).
//
// Each margin is screened in outward-rounded intervals and, where the
// interval does not decide it, computed exactly from the decimals as
// recorded: a reported violation holds of the recorded numbers exactly.
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cfcert/model/parameters.hpp"
#include "cfcert/principle/principles.hpp"

namespace cfcert {

// One vehicle at one output step, its numbers as recorded (decimal text).
struct ObservedVehicle {
  std::string id;
  std::string lane;
  std::string position;  // front bumper along the lane, m
  std::string speed;     // m/s
  std::string leader;    // the vehicle ahead on the lane, empty if none
};

// The principles an audit checks (objectives and well-definedness are
// properties of a model, not of data).
const std::vector<PrincipleId>& audited_principles();

// What the audit checks of a principle, as a formula over the recording.
const char* observed_formula(PrincipleId id);

struct AuditViolation {
  std::string time;   // s, as recorded (the step t of the principle)
  Rational margin;    // exact; < 0
};

// One principle for one (follower, leader) pair.
struct PairAudit {
  std::uint64_t checked = 0;     // output steps (or transitions) checked
  std::uint64_t violations = 0;
  std::optional<AuditViolation> first, worst;
};

struct AuditResult {
  std::uint64_t steps = 0;            // output steps read
  std::uint64_t vehicle_steps = 0;    // vehicles x steps read
  std::uint64_t followed_steps = 0;   // of those, with a leader on the lane
  // principle -> (follower, leader) -> its audit; pairs never violating
  // are counted in `checked` only.
  std::map<PrincipleId, std::map<std::pair<std::string, std::string>, PairAudit>> pairs;
  std::uint64_t exact_evaluations = 0;  // margins the intervals left undecided
};

class Auditor {
 public:
  // principles: empty for every audited one.
  Auditor(const ParameterSet& parameters, std::vector<PrincipleId> principles);
  ~Auditor();
  Auditor(const Auditor&) = delete;
  Auditor& operator=(const Auditor&) = delete;

  // The vehicles of one output step at `time` (decimal text, s), steps in
  // increasing time. A vehicle with an empty leader has none. Throws
  // std::invalid_argument for a time not after the previous one, a number
  // that is not a decimal, a vehicle twice in the step, or a leader that is
  // the vehicle itself or not in the step.
  void step(const std::string& time, const std::vector<ObservedVehicle>& vehicles);
  AuditResult finish();

 private:
  struct Impl;
  Impl* impl_;
};

// A recorded number's text: an optional sign, digits and at most one
// decimal point ("12.5", "-0.000001", ".5"); no exponent, hex or space.
bool is_decimal_text(const std::string& text);

// Fills each vehicle's leader: the nearest vehicle ahead on the same lane
// (by position; ties by id).
void assign_leaders(std::vector<ObservedVehicle>& vehicles);

}  // namespace cfcert
