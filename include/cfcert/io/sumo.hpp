#pragma once
// SUMO's files (docs/sumo.md): a vType of a route file as a cfcert spec,
// a spec as a vType, read and written with pugixml.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfcert/engine/audit.hpp"
#include "cfcert/io/spec.hpp"
#include "cfcert/number/rational.hpp"

namespace cfcert {

struct SumoImportOptions {
  std::string file;      // a route (or additional) file holding the vType
  std::string vtype_id;
  Rational step_length{1};             // SUMO's --step-length, s (its default 1 s)
  std::optional<Rational> lane_speed;  // the lane's speed limit, m/s: with it, the speed factor counts
  // Refuse a vType whose IDM would run more sub-steps at step_length than
  // sumo-idm carries (off where a later --set dt decides the step).
  bool check_substeps = true;
};

struct SumoImport {
  nlohmann::json spec;                // a spec (docs/spec.md), numbers as exact strings
  std::vector<std::string> warnings;  // attributes not used, and why
};

// The spec of the vType: its model, its attributes mapped onto parameters
// (docs/sumo.md), dt the step length, a stationary leader. Throws
// InputError (the file, the vType's XPath, what was expected) for a
// missing file or vType, an attribute that is not a number or out of
// range, and what cfcert cannot run as SUMO does (another car-following
// model, an action step other than the step, delta other than 4).
SumoImport import_sumo_vtype(const SumoImportOptions& options);

// "FILE.rou.xml#ID" split into the file and the vType; InputError (at
// `option`) without a '#'.
SumoImportOptions parse_sumo_reference(const std::string& reference, const std::string& option);

// A SUMO route file holding the spec's model as a vType `id`: its
// attributes from the spec's parameters (docs/sumo.md); a mu range, with a
// lane speed, as the speed factor's cut-offs (normc). Throws InputError for
// a spec whose model is not a SUMO model, or whose parameters range where
// SUMO's vType holds one value.
std::string export_sumo_vtype(const Spec& spec, const std::string& id,
                              const std::optional<Rational>& lane_speed = std::nullopt);

// Recorded trajectories for `cfcert audit`: SUMO's FCD output
// (--fcd-output; each vehicle's leader is the nearest vehicle ahead on its
// lane), or a CSV with the columns id, t, x, v, lane and optionally leader
// (docs/sumo.md). Each output step goes to `step` in time order. Throws
// InputError naming the file and the element or line.
void read_fcd(const std::string& file, const std::function<void(const std::string& time,
                                                              std::vector<ObservedVehicle>& vehicles)>& step);
void read_trajectory_csv(const std::string& file,
                         const std::function<void(const std::string& time, std::vector<ObservedVehicle>& vehicles)>& step);

}  // namespace cfcert
