#include "cfcert/io/sumo.hpp"

#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include <pugixml.hpp>

#include "cfcert/io/csv.hpp"
#include "cfcert/io/errors.hpp"
#include "cfcert/model/custom.hpp"
#include "cfcert/model/sumo_models.hpp"

namespace cfcert {

namespace {

// SUMO 1.15's passenger-car defaults (src/utils/vehicle/SUMOVTypeParameter.cpp,
// src/microsim/cfmodels/MSCFModel.cpp, MSCFModel_IDM.cpp): the values a
// vType takes for an attribute it does not give.
const std::map<std::string, std::string> passenger_defaults = {
    {"accel", "2.6"}, {"decel", "4.5"}, {"emergencyDecel", "9"}, {"tau", "1"},   {"minGap", "2.5"},
    {"length", "5"},  {"maxSpeed", "55.55"}, {"speedFactor", "1"}, {"speedDev", "0.1"},
    {"sigma", "0.5"}, {"delta", "4"},   {"stepping", "0.25"},
};
// SUMO cuts its speed-factor distribution normc(mean, dev, 0.2, 2) there.
const char* const speed_factor_min = "0.2";
const char* const speed_factor_max = "2";

// Attributes that do not change how SUMO's car-following model moves a
// vehicle on one lane: named in a warning, never dropped silently.
const std::set<std::string> display_only = {
    "color", "guiShape", "width", "height", "imgFile", "osgFile", "emissionClass", "personCapacity",
    "containerCapacity", "boardingDuration", "loadingDuration", "probability", "laneChangeModel",
    "latAlignment", "minGapLat", "maxSpeedLat", "mass", "jmCrossingGap", "jmIgnoreKeepClearTime",
    "jmDriveAfterYellowTime", "jmDriveAfterRedTime", "jmDriveRedSpeed", "jmIgnoreFoeProb", "jmIgnoreFoeSpeed",
    "jmSigmaMinor", "jmTimegapMinor", "impatience", "collisionMinGapFactor", "desiredMaxSpeed",
    "scale", "manoeuverAngleTimes", "parkingBadges", "carriageLength", "locomotiveLength", "carriageGap",
    "timeToTeleport", "timeToTeleportBidi", "speedFactorPremature", "lcStrategic", "lcCooperative",
    "lcSpeedGain", "lcKeepRight", "lcOvertakeRight", "lcLookaheadLeft", "lcSpeedGainRight",
    "lcSublane", "lcPushy", "lcPushyGap", "lcAssertive", "lcImpatience", "lcTimeToImpatience",
    "lcAccelLat", "lcMaxSpeedLatStanding", "lcMaxSpeedLatFactor", "lcTurnAlignmentDistance",
    "lcLaneDiscipline", "lcSigma", "lcKeepRightAcceptanceTime", "lcOvertakeDeltaSpeedFactor"};

std::string vtype_path(const std::string& id) { return "/vType[@id='" + id + "']"; }

Rational attribute_number(const std::string& file, const std::string& path, const std::string& text,
                          const Rational& lo, const Rational& hi, const std::string& unit) {
  const auto q = parse_rational(text);
  if (!q) throw InputError(file, path, "a decimal number", "\"" + text + "\"");
  if (*q < lo || hi < *q)
    throw InputError(file, path, "a number in [" + to_exact_string(lo) + ", " + to_exact_string(hi) + "] " + unit,
                     text);
  return *q;
}

// SUMO 1.15 rounds each vehicle's drawn speed factor to 4 decimals
// (MSVehicleType::computeChosenSpeedDeviation). The values a factor in
// [lo, hi] can become, ties and a double's error either way included.
std::pair<Rational, Rational> rounded_by_sumo(const Rational& lo, const Rational& hi) {
  const Rational scale(10000), slack(1, 1000000000), half(1, 2);
  const Rational lower = ceil_of(lo * scale - half - slack) / scale;
  const Rational upper = floor_of(hi * scale + half + slack) / scale;
  return {lower, upper};
}

// [lo, hi] of a speedFactor as SUMO draws and rounds it: a number, or
// normc(mean, dev, min, max); norm(mean, dev) has no cut-offs.
std::pair<Rational, Rational> speed_factor_range(const std::string& file, const std::string& path,
                                                 const std::string& factor, const Rational& dev, bool dev_given) {
  const auto number = parse_rational(factor);
  if (number) {
    if (!(Rational(0) < *number)) throw InputError(file, path + "/@speedFactor", "a factor > 0", factor);
    if (dev == Rational(0)) return rounded_by_sumo(*number, *number);
    return rounded_by_sumo(*parse_rational(speed_factor_min), *parse_rational(speed_factor_max));
  }
  const auto open = factor.find('(');
  const std::string kind = factor.substr(0, open);
  if (open == std::string::npos || factor.back() != ')' || (kind != "norm" && kind != "normc"))
    throw InputError(file, path + "/@speedFactor", "a number, norm(mean, dev) or normc(mean, dev, min, max)", factor);
  std::vector<Rational> args;
  std::stringstream in(factor.substr(open + 1, factor.size() - open - 2));
  for (std::string cell; std::getline(in, cell, ',');) {
    const auto first = cell.find_first_not_of(' '), last = cell.find_last_not_of(' ');
    const auto q = first == std::string::npos ? std::nullopt : parse_rational(cell.substr(first, last - first + 1));
    if (!q) throw InputError(file, path + "/@speedFactor", "decimal numbers as the distribution's arguments", factor);
    args.push_back(*q);
  }
  if ((kind == "norm" && args.size() != 2) || (kind == "normc" && args.size() != 4))
    throw InputError(file, path + "/@speedFactor", kind == "norm" ? "norm(mean, dev)" : "normc(mean, dev, min, max)", factor);
  // SUMO's speedDev, when given, is the distribution's deviation.
  const Rational spread = dev_given ? dev : args[1];
  if (spread == Rational(0)) return rounded_by_sumo(args[0], args[0]);
  if (kind == "norm")
    throw InputError(file, path + "/@speedFactor",
                     "a number or normc(mean, dev, min, max) (SUMO's norm has no cut-offs: its factors are unbounded)", factor);
  if (args[3] < args[2] || !(Rational(0) < args[2]))
    throw InputError(file, path + "/@speedFactor", "0 < min <= max", factor);
  return rounded_by_sumo(args[2], args[3]);
}

}  // namespace

SumoImportOptions parse_sumo_reference(const std::string& reference, const std::string& option) {
  const auto hash = reference.rfind('#');
  if (hash == std::string::npos || hash == 0 || hash + 1 == reference.size())
    throw InputError("command line", option, "FILE#VTYPE (a SUMO route file and the id of a vType in it)",
                     "\"" + reference + "\"");
  SumoImportOptions o;
  o.file = reference.substr(0, hash);
  o.vtype_id = reference.substr(hash + 1);
  return o;
}

SumoImport import_sumo_vtype(const SumoImportOptions& options) {
  const std::string& file = options.file;
  if (!std::filesystem::is_regular_file(file)) throw IoError("cannot read " + file);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(file.c_str());
  if (!parsed) {
    // pugixml reports a byte offset: the line makes it findable.
    std::string path = "byte " + std::to_string(parsed.offset);
    throw InputError(file, path, "well-formed XML", parsed.description());
  }
  const std::string& id = options.vtype_id;
  const pugi::xml_node vtype = doc.find_node([&](const pugi::xml_node& n) {
    return std::string(n.name()) == "vType" && id == n.attribute("id").value();
  });
  const std::string path = vtype_path(id);
  if (!vtype) {
    std::string ids;
    for (const pugi::xpath_node& n : doc.select_nodes("//vType"))
      ids += std::string(ids.empty() ? "" : ", ") + n.node().attribute("id").value();
    throw InputError(file, path, "a vType of that id" + (ids.empty() ? std::string(" (the file has none)") : " (the file has " + ids + ")"),
                     "none");
  }
  std::size_t same_id = 0;
  for (const pugi::xpath_node& n : doc.select_nodes("//vType"))
    if (id == n.node().attribute("id").value()) ++same_id;
  if (same_id > 1)
    throw InputError(file, path, "one vType of that id (SUMO refuses a repeated id)", std::to_string(same_id) + " of them");
  SumoImport out;
  std::map<std::string, std::string> given;
  for (const pugi::xml_attribute& a : vtype.attributes()) given[a.name()] = a.value();
  // SUMO's older form: <carFollowing-IDM .../> inside the vType names the
  // model and carries its parameters, over the vType's own.
  std::string nested_model;
  for (const pugi::xml_node& child : vtype.children()) {
    const std::string name = child.name();
    if (child.type() != pugi::node_element || name.rfind("carFollowing-", 0) != 0) continue;
    if (!nested_model.empty())
      throw InputError(file, path + "/" + name, "one car-following element in the vType", "a second one");
    nested_model = name.substr(std::string("carFollowing-").size());
    for (const pugi::xml_attribute& a : child.attributes()) given[a.name()] = a.value();
  }
  if (!nested_model.empty()) given["carFollowModel"] = nested_model;
  const std::string cf = given.count("carFollowModel") ? given["carFollowModel"] : "Krauss";
  if (cf != "IDM" && cf != "Krauss")
    throw InputError(file, path + "/@carFollowModel",
                     "IDM or Krauss (cfcert runs them as sumo-idm and sumo-krauss; docs/sumo.md lists what it supports)",
                     "\"" + cf + "\"");
  const bool idm = cf == "IDM";
  if (given.count("vClass") && given["vClass"] != "passenger")
    for (const char* key : {"accel", "decel", "emergencyDecel", "minGap", "length", "maxSpeed", "speedDev"})
      if (!given.count(key))
        throw InputError(file, path + "/@" + key,
                         "the attribute given: cfcert knows SUMO's passenger defaults only, and vClass is " + given["vClass"],
                         "nothing");
  const auto value = [&](const std::string& key) {
    return given.count(key) ? given.at(key) : passenger_defaults.at(key);
  };
  const auto number = [&](const std::string& key, const char* lo, const char* hi, const std::string& unit) {
    return attribute_number(file, path + "/@" + key, value(key), *parse_rational(lo), *parse_rational(hi), unit);
  };
  const Rational accel = number("accel", "0.001", "100", "m/s^2"), decel = number("decel", "0.001", "100", "m/s^2");
  const Rational emergency = number("emergencyDecel", "0", "100", "m/s^2");
  const Rational tau = number("tau", "0.001", "20", "s"), min_gap = number("minGap", "0", "100", "m");
  const Rational length = number("length", "0.001", "1000", "m"), max_speed = number("maxSpeed", "0.001", "1000", "m/s");
  const Rational stepping = idm ? number("stepping", "0.001", "100", "s") : Rational(0);
  if (idm && !(number("delta", "0", "100", "") == Rational(4)))
    throw InputError(file, path + "/@delta", "4 (sumo-idm writes SUMO's default exponent as ^4)", value("delta"));
  const Rational sigma = idm ? Rational(0) : number("sigma", "0", "1", "");
  const Rational dev = number("speedDev", "0", "10", "");
  const Rational step = options.step_length;
  if (emergency < decel)
    throw InputError(file, path + "/@emergencyDecel",
                     "at least decel (" + value("decel") + " m/s^2): SUMO 1.15 stops on an assertion otherwise", value("emergencyDecel"));
  if (idm && options.check_substeps && sumo_idm_substeps(step, stepping) > sumo_idm_max_substeps)
    throw InputError(file, path + "/@stepping",
                     "a stepping that gives SUMO's IDM at most " + std::to_string(sumo_idm_max_substeps) +
                         " sub-steps per step (step length " + to_exact_string(step) + " s: " +
                         std::to_string(sumo_idm_substeps(step, stepping)) + " sub-steps)",
                     value("stepping"));
  if (given.count("actionStepLength")) {
    const Rational action = attribute_number(file, path + "/@actionStepLength", given["actionStepLength"], Rational(0),
                                             Rational(1000), "s");
    if (!(action == step))
      throw InputError(file, path + "/@actionStepLength",
                       "the step length " + to_exact_string(step) + " s (cfcert models a decision every step)",
                       given["actionStepLength"]);
  }
  if (!(min_gap + length <= Rational(1000)))
    throw InputError(file, path + "/@minGap", "minGap + length at most 1000 m", to_exact_string(min_gap + length));

  // The desired speed: SUMO's min(maxSpeed, lane speed x speed factor).
  nlohmann::json parameters = nlohmann::json::object();
  std::optional<std::pair<Rational, Rational>> mu_range;
  Rational mu = max_speed;
  if (options.lane_speed) {
    const auto [lo, hi] = speed_factor_range(file, path, value("speedFactor"), dev, given.count("speedDev") > 0);
    const auto desired = [&](const Rational& f) {
      const Rational s = *options.lane_speed * f;
      return s < max_speed ? s : max_speed;
    };
    if (desired(lo) == desired(hi)) mu = desired(lo);
    else mu_range = {desired(lo), desired(hi)};
  } else {
    for (const char* key : {"speedFactor", "speedDev"})
      if (given.count(key))
        out.warnings.push_back(std::string(key) + " not used: without --lane-speed the lane never limits the vehicle, "
                               "whose desired speed is then its maxSpeed");
  }
  parameters["zeta"] = to_exact_string(length + min_gap);
  parameters["zeta_min"] = to_exact_string(length);
  parameters["tau"] = to_exact_string(tau);
  parameters["alpha"] = to_exact_string(accel);
  parameters["beta"] = to_exact_string(decel);
  if (mu_range) parameters["mu"] = {{"min", to_exact_string(mu_range->first)}, {"max", to_exact_string(mu_range->second)}};
  else parameters["mu"] = to_exact_string(mu);
  if (idm) parameters["stepping"] = to_exact_string(stepping);
  else parameters["sigma"] = to_exact_string(sigma);
  parameters["emergency_decel"] = to_exact_string(emergency);
  parameters["max_speed"] = to_exact_string(max_speed);

  static const std::set<std::string> mapped = {"id", "carFollowModel", "vClass", "accel", "decel", "emergencyDecel",
                                               "tau", "minGap", "length", "maxSpeed", "speedFactor", "speedDev",
                                               "stepping", "delta", "actionStepLength"};
  for (const auto& [key, text] : given) {
    if (mapped.count(key) && (idm || (key != "stepping" && key != "delta"))) continue;
    if (key == "sigma" && idm) out.warnings.push_back("sigma not used: SUMO's IDM does not dawdle");
    else if (key == "sigma") continue;
    else if (key == "stepping" || key == "delta") out.warnings.push_back(key + " not used: SUMO's Krauss does not use it");
    else if (key == "apparentDecel" && idm) out.warnings.push_back("apparentDecel not used: SUMO's IDM does not read its leader's deceleration");
    else if (key == "apparentDecel")
      out.warnings.push_back("apparentDecel not used: it is what this vType's followers read; sumo-krauss takes its leader's "
                             "to be its own decel (a leader of the same vType)");
    else if (display_only.count(key)) out.warnings.push_back(key + " not used: it does not change car following on one lane");
    else out.warnings.push_back(key + " not used: cfcert does not know this attribute");
  }
  for (const pugi::xml_node& child : vtype.children())
    if (child.type() == pugi::node_element && std::string(child.name()).rfind("carFollowing-", 0) != 0)
      out.warnings.push_back(std::string("<") + child.name() + "> not used: cfcert reads the vType's attributes only");

  nlohmann::json spec;
  spec["description"] = "SUMO vType " + id + " of " + std::filesystem::path(file).filename().string() +
                        " (carFollowModel " + cf + "), step length " + to_exact_string(step) + " s" +
                        (options.lane_speed ? ", lane speed " + to_exact_string(*options.lane_speed) + " m/s" : "");
  spec["model"] = idm ? "sumo-idm" : "sumo-krauss";
  spec["parameters"] = parameters;
  spec["dt"] = to_exact_string(step);
  spec["leader"] = {{"type", "stationary"}};
  if (mu_range) {
    // The certify domain's defaults derive from mu: give them for its largest value.
    const Rational m = mu_range->second, reaction(1);
    const Rational stop = m * reaction + m * m / (Rational(2) * decel);
    spec["domain"] = {{"v", {{"min", "0"}, {"max", to_exact_string(m)}}},
                      {"z", {{"min", "0"}, {"max", to_exact_string(length + min_gap + m * tau + Rational(2) * stop)}}}};
  }
  out.spec = spec;
  return out;
}

std::string export_sumo_vtype(const Spec& spec, const std::string& id, const std::optional<Rational>& lane_speed) {
  const CustomModel* cm = spec.parameters.custom();
  const char* text = cm ? sumo_model_text(cm->source.name) : nullptr;
  if (!text)
    throw InputError(spec.source, "/model", "a SUMO model (sumo-idm or sumo-krauss) to export as a vType",
                     std::string("\"") + model_info(spec.model, spec.parameters).name + "\"");
  // The definition must be cfcert's own: an edited formula of the same name is not SUMO's model.
  const Spec reference = default_spec(cm->source.name);
  if (reference.parameters.custom()->hash != cm->hash)
    throw InputError(spec.source, "/model",
                     cm->source.name + " as cfcert defines it (cfcert models --formula " + cm->source.name + ")",
                     "a model of that name with another definition");
  // SUMO draws the speed factor from a distribution, nothing else: a
  // certified mu range becomes its cut-offs on the lane given.
  std::optional<RationalRange> mu_range;
  for (const auto& [pid, range] : spec.parameter_ranges) {
    const std::string where = std::string("/parameters/") + parameter_info(pid).name;
    if (pid != ParameterId::mu)
      throw InputError(spec.source, where,
                       "one value (SUMO draws only the speed factor from a distribution; a vType holds one value of every other attribute)",
                       "a range");
    if (!lane_speed)
      throw InputError(spec.source, where, "one value, or --lane-speed L to export the range as speedFactor's cut-offs on that lane",
                       "a range");
    mu_range = range;
  }
  const auto own = [&](const std::string& name) {
    const auto i = own_parameter_index(*cm, name);
    if (!i) throw std::logic_error("export_sumo_vtype: no parameter " + name);
    return spec.parameters.own()[*i];
  };
  const ParameterSet& p = spec.parameters;
  pugi::xml_document doc;
  pugi::xml_node routes = doc.append_child("routes");
  const Rational mu = p[ParameterId::mu], max_speed = own("max_speed");
  const auto decimal = [&](const Rational& q) {
    const std::string t = to_exact_string(q);
    if (t.find('/') != std::string::npos)
      throw InputError(spec.source, "/parameters", "values with a terminating decimal (SUMO reads decimals)", t);
    return t;
  };
  if (id.empty()) throw InputError("command line", "--id", "a vType id (SUMO refuses an empty one)", "\"\"");
  if (own("emergency_decel") < p[ParameterId::beta])
    throw InputError(spec.source, "/parameters/emergency_decel",
                     "at least beta (" + to_exact_string(p[ParameterId::beta]) + " m/s^2): SUMO 1.15 stops on an assertion otherwise",
                     to_exact_string(own("emergency_decel")));
  if (lane_speed && to_exact_string(*lane_speed).find('/') != std::string::npos)
    throw InputError("command line", "--lane-speed", "a decimal number of m/s", to_exact_string(*lane_speed));
  // SUMO rounds a drawn speed factor to 4 decimals: factors of 4 decimals
  // are kept as they are.
  const Rational scale(10000);
  const auto four_decimals = [&](const Rational& q) { return floor_of(q * scale) == q * scale; };
  std::string speed_factor = "1", speed_dev = "0", comment;
  if (!mu_range && max_speed < mu)
    throw InputError(spec.source, "/parameters/max_speed", "at least mu (SUMO's desired speed is at most maxSpeed)",
                     to_exact_string(max_speed));
  if (!mu_range && lane_speed) {
    const Rational f = mu / *lane_speed;
    if (!four_decimals(f))
      throw InputError(spec.source, "/parameters/mu",
                       "a speed whose factor over the lane speed " + to_exact_string(*lane_speed) +
                           " m/s has at most 4 decimals (SUMO rounds the factor so)",
                       to_exact_string(f));
    speed_factor = to_exact_string(f);
    comment = "The vehicle's desired speed mu = " + to_exact_string(mu) + " m/s is SUMO's min(maxSpeed, lane speed x speedFactor) on a lane of " +
              to_exact_string(*lane_speed) + " m/s. ";
  }
  if (mu_range) {
    // SUMO's desired speed min(maxSpeed, L f) for f in [lo, hi] lies in the
    // range when maxSpeed reaches its min.
    if (max_speed < mu_range->lo)
      throw InputError(spec.source, "/parameters/max_speed",
                       "at least mu's min " + to_exact_string(mu_range->lo) + " m/s (SUMO's desired speed is at most maxSpeed)",
                       to_exact_string(max_speed));
    // Cut-offs of 4 decimals inside the range: SUMO's rounded draws stay in it.
    const Rational lo = ceil_of(mu_range->lo / *lane_speed * scale) / scale;
    const Rational hi = floor_of(mu_range->hi / *lane_speed * scale) / scale;
    const std::string lo_text = to_exact_string(lo), hi_text = to_exact_string(hi);
    if (hi < lo)
      throw InputError(spec.source, "/parameters/mu",
                       "a range holding a speed factor of 4 decimals on the lane of " + to_exact_string(*lane_speed) +
                           " m/s (SUMO rounds each drawn factor to 4 decimals)",
                       "[" + to_exact_string(mu_range->lo) + ", " + to_exact_string(mu_range->hi) + "]");
    speed_factor = "normc(" + decimal((lo + hi) / Rational(2)) + ",0.1," + lo_text + "," + hi_text + ")";
    speed_dev = "0.1";
    comment = "The vehicle's desired speed is SUMO's min(maxSpeed, lane speed x speedFactor): on a lane of " +
              to_exact_string(*lane_speed) + " m/s the speed factor's cut-offs keep it in the certified range [" +
              to_exact_string(mu_range->lo) + ", " + to_exact_string(mu_range->hi) +
              "] m/s, whatever SUMO draws, unless a vehicle's departSpeed is above the lane speed x " + hi_text +
              " (SUMO then raises its factor). ";
  } else if (!lane_speed) {
    comment = "The vehicle's desired speed mu = " + to_exact_string(mu) +
              " m/s is SUMO's min(maxSpeed, lane speed x speedFactor): " +
              (mu == max_speed ? std::string("a lane at least this fast") : "a lane of " + to_exact_string(mu) + " m/s") +
              " with speedFactor 1 and speedDev 0 gives it. ";
  }
  routes.append_child(pugi::node_comment)
      .set_value((" cfcert sumo export: " + (spec.source.empty() ? std::string("spec") : spec.source) + ". " + comment).c_str());
  pugi::xml_node v = routes.append_child("vType");
  const auto set = [&](const char* key, const std::string& value) { v.append_attribute(key).set_value(value.c_str()); };
  set("id", id);
  const bool idm = cm->source.name == "sumo-idm";
  set("carFollowModel", idm ? "IDM" : "Krauss");
  set("accel", decimal(p[ParameterId::alpha]));
  set("decel", decimal(p[ParameterId::beta]));
  set("emergencyDecel", decimal(own("emergency_decel")));
  set("tau", decimal(p[ParameterId::tau]));
  set("minGap", decimal(p[ParameterId::zeta] - p[ParameterId::zeta_min]));
  set("length", decimal(p[ParameterId::zeta_min]));
  set("maxSpeed", decimal(max_speed));
  if (idm) {
    set("delta", "4");
    set("stepping", decimal(own("stepping")));
  } else {
    set("sigma", decimal(p[ParameterId::sigma]));
  }
  set("speedFactor", speed_factor);
  set("speedDev", speed_dev);
  std::ostringstream out;
  doc.save(out, "  ");
  return out.str();
}

void read_fcd(const std::string& file,
              const std::function<void(const std::string& time, std::vector<ObservedVehicle>& vehicles)>& step) {
  if (!std::filesystem::is_regular_file(file)) throw IoError("cannot read " + file);
  pugi::xml_document doc;
  const pugi::xml_parse_result parsed = doc.load_file(file.c_str(), pugi::parse_default & ~pugi::parse_wconv_attribute);
  if (!parsed) throw InputError(file, "byte " + std::to_string(parsed.offset), "well-formed XML", parsed.description());
  const pugi::xml_node root = doc.child("fcd-export");
  if (!root) throw InputError(file, "/", "SUMO's FCD output (a <fcd-export> element)", doc.first_child().name());
  std::vector<ObservedVehicle> vehicles;
  std::size_t count = 0;
  for (const pugi::xml_node& ts : root.children("timestep")) {
    ++count;
    const std::string where = "/fcd-export/timestep[" + std::to_string(count) + "]";
    const pugi::xml_attribute time = ts.attribute("time");
    if (!time) throw InputError(file, where + "/@time", "the step's time", "nothing");
    if (!is_decimal_text(time.value()))
      throw InputError(file, where + "/@time", "a decimal number of seconds", std::string("\"") + time.value() + "\"");
    vehicles.clear();
    std::size_t k = 0;
    for (const pugi::xml_node& v : ts.children("vehicle")) {
      ++k;
      ObservedVehicle o;
      for (const char* key : {"id", "pos", "speed", "lane"})
        if (!v.attribute(key))
          throw InputError(file, where + "/vehicle[" + std::to_string(k) + "]/@" + key,
                           "the attribute (SUMO writes id, pos, speed and lane unless --fcd-output.attributes leaves them out)",
                           "nothing");
      o.id = v.attribute("id").value();
      o.position = v.attribute("pos").value();
      o.speed = v.attribute("speed").value();
      o.lane = v.attribute("lane").value();
      for (const auto& [key, text] : {std::pair<const char*, const std::string*>{"pos", &o.position}, {"speed", &o.speed}})
        if (!is_decimal_text(*text))
          throw InputError(file, where + "/vehicle[" + std::to_string(k) + "]/@" + key, "a decimal number such as 12.5",
                           "\"" + *text + "\"");
      vehicles.push_back(std::move(o));
    }
    assign_leaders(vehicles);
    try {
      step(time.value(), vehicles);
    } catch (const std::invalid_argument& e) {
      throw InputError(file, where, "steps in time order, each vehicle once, leaders among the step's vehicles", e.what());
    }
  }
}

void read_trajectory_csv(const std::string& file,
                         const std::function<void(const std::string& time, std::vector<ObservedVehicle>& vehicles)>& step) {
  std::ifstream in(file);
  if (!in) throw IoError("cannot read " + file);
  std::string line, header;
  std::size_t number = 0;
  while (std::getline(in, header) && (++number, header.empty() || header[0] == '#')) {}
  if (header.rfind("\xEF\xBB\xBF", 0) == 0) header = header.substr(3);  // a UTF-8 byte-order mark
  std::map<std::string, std::size_t> column;
  const auto names = csv_cells(header);
  for (std::size_t i = 0; i < names.size(); ++i)
    if (!column.emplace(names[i], i).second)
      throw InputError(file, "line " + std::to_string(number), "each column named once", "\"" + names[i] + "\" twice");
  for (const char* key : {"id", "t", "x", "v", "lane"})
    if (!column.count(key))
      throw InputError(file, "line " + std::to_string(number), "a header naming the columns id, t, x, v, lane (and leader)",
                       "\"" + header + "\"");
  const bool given_leaders = column.count("leader") > 0;
  std::vector<ObservedVehicle> vehicles;
  std::string time;
  std::size_t first_line = 0;
  const auto flush = [&] {
    if (vehicles.empty()) return;
    if (!given_leaders) assign_leaders(vehicles);
    try {
      step(time, vehicles);
    } catch (const std::invalid_argument& e) {
      throw InputError(file, "line " + std::to_string(first_line),
                       "rows grouped by t in time order, each vehicle once per t, leaders among that t's vehicles", e.what());
    }
    vehicles.clear();
  };
  while (std::getline(in, line)) {
    ++number;
    if (line.empty() || line[0] == '#') continue;
    const auto cells = csv_cells(line);
    if (cells.size() != names.size())
      throw InputError(file, "line " + std::to_string(number), std::to_string(names.size()) + " columns, as the header",
                       std::to_string(cells.size()));
    for (const char* key : {"t", "x", "v"})
      if (!is_decimal_text(cells[column[key]]))
        throw InputError(file, "line " + std::to_string(number) + ", column " + key, "a decimal number such as 12.5",
                         "\"" + cells[column[key]] + "\"");
    const std::string& t = cells[column["t"]];
    if (t != time) {
      flush();
      time = t;
      first_line = number;
    }
    ObservedVehicle o;
    o.id = cells[column["id"]];
    o.position = cells[column["x"]];
    o.speed = cells[column["v"]];
    o.lane = cells[column["lane"]];
    if (given_leaders) o.leader = cells[column["leader"]];
    vehicles.push_back(std::move(o));
  }
  flush();
}

}  // namespace cfcert
