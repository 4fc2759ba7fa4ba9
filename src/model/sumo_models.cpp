#include "cfcert/model/sumo_models.hpp"

#include <algorithm>
#include <map>

namespace cfcert {

namespace {

// One SUMO IDM sub-step (MSCFModel_IDM::_v, src/microsim/cfmodels/
// MSCFModel_IDM.cpp): from speed `v` and bumper gap `g` behind a leader
// at `lead`, desired gap `s`, gap clamped at NUMERICAL_EPS = 0.001 m,
// speed clamped at 0, the gap shrunk by the sub-step's closing only.
// `min_gap` is "ms" for followSpeed (respectMinGap) and "0" for freeSpeed.
void idm_substeps(std::map<std::string, std::string>& lets, const std::string& prefix, int n,
                  const std::string& gap0, const std::string& lead, const std::string& min_gap) {
  const std::string N = std::to_string(n);
  std::string v = "v", g = gap0;
  for (int i = 1; i <= n; ++i) {
    const std::string vi = prefix + "_v" + std::to_string(i), gi = prefix + "_g" + std::to_string(i);
    const std::string clamped = "max(0.001, " + g + ")";
    const std::string s = "(max(0, " + v + " * tau + " + v + " * (" + v + " - " + lead + ") / tsa) + " + min_gap + ")";
    lets[vi] = "max(0, " + v + " + e * alpha * (1 - (" + v + " / max(0.001, mu))^4 - " + s + "^2 / " + clamped +
               "^2) / " + N + ")";
    if (i < n) lets[gi] = clamped + " - max(0, e * (" + vi + " - " + lead + ") / " + N + ")";
    v = vi;
    g = gi;
  }
}

std::string json_string(const std::string& s) {
  std::string out = "\"";
  for (char c : s) out += c == '"' ? std::string("\\\"") : std::string(1, c);
  return out + "\"";
}

std::string sumo_idm_text() {
  std::map<std::string, std::string> lets;
  lets["ms"] = "zeta - zeta_min";                 // SUMO's minGap, m
  lets["gap"] = "z - zeta_min";                   // bumper-to-bumper gap, m (gap2pred + minGap)
  lets["tsa"] = "2 * sqrt(alpha * beta)";         // myTwoSqrtAccelDecel
  std::string follow, free;
  for (int n = 1; n <= sumo_idm_max_substeps; ++n) {
    const std::string N = std::to_string(n);
    idm_substeps(lets, "f" + N, n, "gap", "v_L", "ms");
    idm_substeps(lets, "r" + N, n, "1000000", "mu", "0");
    const std::string fv = "f" + N + "_v" + N, rv = "r" + N + "_v" + N;
    if (n < sumo_idm_max_substeps) {
      const std::string bound = "substeps <= " + std::to_string(n);
      follow += "if(" + bound + ", " + fv + ", ";
      free += "if(" + bound + ", " + rv + ", ";
    } else {
      follow += fv + std::string(n - 1, ')');
      free += rv + std::string(n - 1, ')');
    }
  }
  lets["follow"] = follow;                        // followSpeed
  lets["free"] = free;                            // freeSpeed, v <= mu
  // MSVehicle::planMoveInternal: the free speed at least NUMERICAL_EPS
  // (MAX2(NUMERICAL_EPS, freeSpeed(...))), never above the lane's speed.
  lets["v_pos"] = "min(follow, max(0.001, free), mu)";
  // MSCFModel::finalizeSpeed with MSCFModel_IDM::minNextSpeed.
  lets["v_min"] = "min(max(v - e * max(beta, min(emergency_decel, 1.5)), 0), max(v_pos, max(v - e * emergency_decel, 0)))";
  lets["v_max"] = "min(v_pos, v + e * alpha, max_speed)";
  lets["v_final"] = "max(v_min, v_max)";
  std::string out = R"j({
  "name": "sumo-idm",
  "description": "SUMO 1.15's IDM as SUMO runs it (MSCFModel_IDM): sub-steps, gap clamp, speed clamp at 0, finalizeSpeed's bounds and the stop at |v| < NUMERICAL_EPS_SPEED",
  "parameters": {
    "stepping": {"default": 0.25, "unit": "s", "description": "SUMO's cf-attribute stepping", "range": {"min": 0.001, "max": 100}},
    "substeps": {"default": 1, "unit": "1", "description": "the IDM's sub-steps per step, max(1, int(e / stepping + 0.5)) in doubles as SUMO computes it: set from dt and stepping, never by hand", "range": {"min": 1, "max": 1000000}},
    "emergency_decel": {"default": 9, "unit": "m/s^2", "description": "SUMO's emergencyDecel", "range": {"min": 0, "max": 100}},
    "max_speed": {"default": 55.55, "unit": "m/s", "description": "SUMO's vType maxSpeed (mu is the lane's speed for the vehicle, at most this)", "range": {"min": 0.001, "max": 1000}}
  },
  "let": {
)j";
  bool first = true;
  for (const auto& [name, text] : lets) {
    out += std::string(first ? "" : ",\n") + "    " + json_string(name) + ": " + json_string(text);
    first = false;
  }
  out += R"j(
  },
  "defined_when": "v <= mu and substeps <= )j" + std::to_string(sumo_idm_max_substeps) + R"j(",
  "update": "if(v_final < 0.0001 * e, 0, v_final)",
  "phases": [["stopped", "v_next <= 0"], ["accelerating", "v_next > v"], ["cruising", "v_next >= v"], ["decelerating", "v_next < v"]]
}
)j";
  return out;
}

std::string model_json(const std::string& head, const std::map<std::string, std::string>& lets, const std::string& tail) {
  std::string out = head;
  bool first = true;
  for (const auto& [name, text] : lets) {
    out += std::string(first ? "" : ",\n") + "    " + json_string(name) + ": " + json_string(text);
    first = false;
  }
  return out + tail;
}

// SUMO 1.15's default model, Krauss (MSCFModel_Krauss), under SUMO's
// default semi-implicit Euler update, behind a leader of the same vType
// (its apparent deceleration is beta). Names follow SUMO's.
std::string sumo_krauss_text() {
  std::map<std::string, std::string> lets;
  lets["gap"] = "z - zeta";  // gap2pred: bumper to bumper, minGap taken off, m
  // MSCFModel::brakeGap (Euler), the leader braking at beta from v_L:
  // steps = int(speed / speedReduction), headway 0.
  lets["sr"] = "e * beta";   // ACCEL2SPEED(decel), m/s
  lets["lead_steps"] = "floor(v_L / sr)";
  lets["lead_gap"] = "e * (lead_steps * v_L - sr * lead_steps * (lead_steps + 1) / 2)";
  // MSCFModel::maximumSafeStopSpeedEuler(gap + brakeGap, decel, headway = tau):
  // the gap less NUMERICAL_EPS, n whole steps of braking at b = e beta.
  // SUMO's root sqrt(s^2 + 4 (s (2 g / b - t) + t^2)) is written as the
  // equal sqrt((2 t - s)^2 + 8 s g / b), visibly >= 0; past g <= 0 the
  // branch is not taken, so g is held at 0 there and n at >= 0 (as it is).
  lets["stop_gap"] = "gap + lead_gap - 0.001";
  lets["stop_room"] = "max(stop_gap, 0)";
  lets["stop_n"] = "max(0, floor(0.5 - (tau - 0.5 * sqrt((2 * tau - e)^2 + 8 * e * stop_room / sr)) / e))";
  lets["stop_h"] = "0.5 * stop_n * (stop_n - 1) * sr * e + stop_n * sr * tau";
  lets["stop_speed"] = "if(stop_gap <= 0, 0, stop_n * sr + (stop_room - stop_h) / (stop_n * e + tau))";
  // MSCFModel::maximumSafeFollowSpeed: a negative gap brakes at emergencyDecel.
  lets["x0"] = "if(gap >= 0, stop_speed, max(v - e * emergency_decel, 0))";
  lets["orig_decel"] = "(v - x0) / e";
  // MSCFModel::calculateEmergencyDeceleration, predMaxDecel = beta: at a gap
  // <= 0, emergencyDecel; else b1 if at most decel (tested without
  // dividing; lead_room >= gap > 0 there), else b2. Each division sits in a
  // branch taken only off its divisor's zero.
  lets["lead_brake"] = "0.5 * v_L^2 / beta";
  lets["lead_room"] = "gap + lead_brake";
  lets["b1"] = "0.5 * v^2 / lead_room";
  lets["b2"] = "0.5 * (v^2 - v_L^2) / gap";
  lets["emergency"] = "if(gap <= 0, emergency_decel, if(lead_room > 0 and 0.5 * v^2 <= beta * lead_room, b1, b2))";
  // EMERGENCY_DECEL_AMPLIFIER = 1.2; not below decel, not above the first plan.
  lets["safe_decel"] = "min(max(1.2 * emergency, beta), orig_decel)";
  lets["v_safe"] =
      "if((emergency_decel < beta or emergency_decel > beta) and orig_decel > beta + 0.001, max(v - e * safe_decel, 0), x0)";
  // MSCFModel_Krauss::followSpeed (min with maxNextSpeed) and the lane's speed
  // from MSVehicle::planMoveInternal.
  lets["v_pos"] = "min(v_safe, v + e * alpha, max_speed, mu)";
  // MSCFModel::finalizeSpeed with MSCFModel::minNextSpeed(Emergency).
  lets["v_min"] = "min(max(v - e * beta, 0), max(v_pos, max(v - e * emergency_decel, 0)))";
  lets["v_max"] = "max(v_min, min(v_pos, v + e * alpha, max_speed))";
  // MSCFModel_Krauss::patchSpeedBeforeLC and dawdle2, eta SUMO's random draw.
  lets["dawdled"] = "max(0, if(v_max < alpha, v_max - e * sigma * v_max * eta, v_max - e * sigma * alpha * eta))";
  lets["v_final"] = "max(v_min, dawdled)";
  return model_json(R"j({
  "name": "sumo-krauss",
  "description": "SUMO 1.15's Krauss as SUMO runs it (MSCFModel_Krauss, Euler update): the safe speed in whole braking steps, emergency braking, finalizeSpeed's bounds, dawdling eta in [0, 1] and the stop at |v| < NUMERICAL_EPS_SPEED",
  "parameters": {
    "emergency_decel": {"default": 9, "unit": "m/s^2", "description": "SUMO's emergencyDecel", "range": {"min": 0, "max": 100}},
    "max_speed": {"default": 55.55, "unit": "m/s", "description": "SUMO's vType maxSpeed (mu is the lane's speed for the vehicle, at most this)", "range": {"min": 0.001, "max": 1000}}
  },
  "inputs": {"eta": {"min": 0, "max": 1}},
  "let": {
)j",
                    lets, R"j(
  },
  "update": "if(v_final < 0.0001 * e, 0, v_final)",
  "phases": [["stopped", "v_next <= 0"], ["emergency-braking", "v_safe < x0"], ["accelerating", "v_next > v"], ["cruising", "v_next >= v"], ["decelerating", "v_next < v"]]
}
)j");
}

}  // namespace

long sumo_idm_substeps(const Rational& e, const Rational& stepping) {
  // MSCFModel_IDM: myIterations = MAX2(1, int(TS / stepping + .5)), in
  // doubles (TS and stepping the nearest doubles of their decimals).
  const double ts = to_nearest_double(e), st = to_nearest_double(stepping);
  const double n = ts / st + .5;
  if (!(n < 1e9)) return 1000000000;
  return std::max(1L, static_cast<long>(n));
}

const char* sumo_model_text(std::string_view name) {
  static const std::string idm = sumo_idm_text(), krauss = sumo_krauss_text();
  if (name == "sumo-idm") return idm.c_str();
  if (name == "sumo-krauss") return krauss.c_str();
  return nullptr;
}

const std::vector<std::string>& sumo_model_names() {
  static const std::vector<std::string> names = {"sumo-idm", "sumo-krauss"};
  return names;
}

const std::vector<std::pair<std::string, std::string>>& sumo_table_defaults(std::string_view name) {
  // SUMO's passenger vType: length 5 m, minGap 2.5 m, tau 1 s, accel
  // 2.6 m/s^2, decel 4.5 m/s^2 (src/utils/vehicle/SUMOVTypeParameter.cpp).
  static const std::vector<std::pair<std::string, std::string>> idm = {
      {"zeta", "7.5"}, {"zeta_min", "5"}, {"tau", "1"}, {"alpha", "2.6"}, {"beta", "4.5"}};
  static const std::vector<std::pair<std::string, std::string>> krauss = {
      {"zeta", "7.5"}, {"zeta_min", "5"}, {"tau", "1"}, {"alpha", "2.6"}, {"beta", "4.5"}, {"sigma", "0.5"}};
  static const std::vector<std::pair<std::string, std::string>> none;
  return name == "sumo-idm" ? idm : name == "sumo-krauss" ? krauss : none;
}

}  // namespace cfcert
