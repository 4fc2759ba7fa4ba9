#include "cfcert/io/certificate.hpp"

#include <cstdlib>
#include <memory>
#include <sstream>

#include "cfcert/io/errors.hpp"
#include "cfcert/io/formats.hpp"
#include "cfcert/io/json_exact.hpp"

namespace cfcert {

using nlohmann::json;

namespace {

constexpr const char* format_name = certificate_format.name;
constexpr int format_version = certificate_format.version;

json names_json(const std::vector<PrincipleId>& ids) {
  json out = json::array();
  for (PrincipleId id : ids) out.push_back(principle_info(id).name);
  return out;
}

json range_json(const Range& r) { return {{"min", to_exact_string(r.lo)}, {"max", to_exact_string(r.hi)}}; }

json problem_json(const CertifyProblem& p) {
  json params = json::object();
  for (const auto& info : parameter_table()) params[info.name] = to_exact_string(p.parameters[info.id]);
  // The state variables by name; a ranging parameter's range under its own
  // name (its variable is parameter_k for the k-th of "ranged").
  json domain = json::object();
  for (int i = 0; i < first_parameter_var; ++i) domain[var_name(static_cast<Var>(i))] = range_json(p.domain[i]);
  json ranged = json::array();
  for (std::size_t k = 0; k < p.ranged.size(); ++k) {
    ranged.push_back(parameter_info(p.ranged[k]).name);
    domain[parameter_info(p.ranged[k]).name] = range_json(p.domain[static_cast<std::size_t>(first_parameter_var) + k]);
  }
  json out = {{"model", model_info(p.model, p.parameters).name},
              {"parameters", params},
              {"leader", leader_to_json(p.leader)},
              {"premises", names_json(p.premises)},
              {"domain", domain}};
  if (!p.ranged.empty()) out["ranged"] = ranged;
  if (p.unbounded.any()) out["unbounded"] = unbounded_json(p.unbounded);
  if (p.gap_from) {
    out["gap_from"] = parameter_info(*p.gap_from).name;
    out["z_range"] = range_json(p.z_range);
  }
  if (p.principle == PrincipleId::maximum_speed) out["constraints"] = names_json(p.options.maximum_speed_constraints);
  add_custom_model_fields(out, p.parameters);
  return out;
}

const char* template_kind(Template::Kind k) {
  switch (k) {
    case Template::time_gap: return "time_gap";
    case Template::stopping_distance: return "stopping_distance";
    case Template::braking_envelope: return "braking_envelope";
    case Template::closing: return "closing";
    case Template::desired_gap: return "desired_gap";
    case Template::energy: return "energy";
  }
  return "?";
}

// A desired gap's scale, an energy's level and tilt.
void template_values_json(const Template& t, json& tj) {
  if (t.kind == Template::desired_gap) tj["k"] = to_exact_string(t.k);
  if (t.kind == Template::energy) {
    tj["level"] = to_exact_string(t.level);
    if (t.tilt != Rational(0)) tj["tilt"] = to_exact_string(t.tilt);
  }
}

json question_json(const CertifyResult& r) {
  json obligations = json::array();
  for (const auto& o : r.obligations) {
    std::uint64_t leaves = 0;
    for (const auto& n : *o.cover) leaves += n.kind != CoverNode::split;
    obligations.push_back({{"name", o.name}, {"boxes", leaves}, {"cover", cover_to_text(*o.cover)}});
  }
  return {{"obligations", obligations}};
}

bool has_covers(const CertifyResult& r) {
  if (r.verdict != Verdict::certified) return false;
  for (const auto& o : r.obligations)
    if (!o.cover) return false;
  return true;
}

// ---- reading ---------------------------------------------------------------

struct Reader {
  const ExactJson& doc;

  [[noreturn]] void fail(const std::string& path, const std::string& expected, const json& got) const {
    throw InputError(doc.source, path.empty() ? "/" : path, expected, describe_json(got));
  }
  const json& member(const json& node, const std::string& path, const char* key, const char* expected) const {
    if (!node.is_object()) fail(path, "an object", node);
    if (!node.contains(key)) throw InputError(doc.source, child_pointer(path, key), expected, "nothing (the key is missing)");
    return node[key];
  }
  std::string text(const json& node, const std::string& path, const char* expected = "a string") const {
    if (!node.is_string()) fail(path, expected, node);
    return node.get<std::string>();
  }
  const json& array(const json& node, const std::string& path, const char* expected) const {
    if (!node.is_array()) fail(path, expected, node);
    return node;
  }
  Rational number(const json& node, const std::string& path) const { return exact_number(doc, node, path); }
  Range range(const json& node, const std::string& path) const {
    Range r{number(member(node, path, "min", "a number"), path + "/min"),
            number(member(node, path, "max", "a number"), path + "/max")};
    if (r.hi < r.lo) throw InputError(doc.source, path, "min <= max", to_exact_string(r.lo) + " > " + to_exact_string(r.hi));
    return r;
  }
  std::vector<PrincipleId> principles(const json& node, const std::string& path, bool as_premises = false) const {
    std::vector<PrincipleId> out;
    const json& a = array(node, path, "an array of principle names");
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::string ip = path + "/" + std::to_string(i);
      const PrincipleId id = parse_principle_name(doc.source, ip, text(a[i], ip));
      if (as_premises && !principle_info(id).premise_form)
        throw InputError(doc.source, ip, "a principle usable as a premise (one with a premise form)",
                         std::string("\"") + principle_info(id).name + "\"");
      out.push_back(id);
    }
    return out;
  }

  ParameterSet parameters(const json& params, const std::string& pp) const {
    ParameterSet out;
    if (!params.is_object()) fail(pp, "an object", params);
    for (const auto& info : parameter_table()) {
      const std::string ip = child_pointer(pp, info.name);
      const Rational q = number(member(params, pp, info.name, "an exact number"), ip);
      if (auto expected = check_parameter(info, q)) throw InputError(doc.source, ip, *expected, to_exact_string(q));
      out.set(info.id, q);
    }
    for (const auto& item : params.items())
      if (!find_parameter(item.key()))
        throw InputError(doc.source, child_pointer(pp, item.key()), "a parameter name", "\"" + item.key() + "\"");
    return out;
  }

  ModelId model(const json& node, const std::string& path) const {
    const std::string name = text(node, path, "a model name");
    const ModelInfo* m = find_model(name);
    if (!m) return ModelId::custom;  // its definition is read by custom_model
    return m->id;
  }

  // A custom model's definition, re-read and hashed again (spec.hpp).
  void custom_model(const json& parent, const std::string& path, ParameterSet& ps) const {
    read_custom_model_fields(doc, parent, path, ps);
  }

  CertifyProblem problem(const json& node, const std::string& path, PrincipleId principle) const {
    CertifyProblem p;
    p.principle = principle;
    p.model = model(member(node, path, "model", "a model name"), path + "/model");
    p.parameters = parameters(member(node, path, "parameters", "an object of every parameter"), path + "/parameters");
    if (p.model == ModelId::custom) custom_model(node, path, p.parameters);
    else refuse_definition_beside_builtin(doc, node, path);
    p.leader = leader_from_json(doc, member(node, path, "leader", "a leader object"), path + "/leader");
    p.premises = principles(member(node, path, "premises", "an array of principle names"), path + "/premises", true);
    if (principle == PrincipleId::maximum_speed) {
      p.options.maximum_speed_constraints =
          principles(member(node, path, "constraints", "an array of principle names"), path + "/constraints");
      if (p.options.maximum_speed_constraints.empty())
        throw InputError(doc.source, path + "/constraints", "at least one constraint for maximum-speed", "an empty array");
    }
    const std::string dp = path + "/domain";
    const json& domain = member(node, path, "domain", "an object of ranges, one per variable");
    for (int i = 0; i < first_parameter_var; ++i) {
      const char* name = var_name(static_cast<Var>(i));
      p.domain[i] = range(member(domain, dp, name, "a range {min, max}"), child_pointer(dp, name));
    }
    for (int i = first_parameter_var; i < var_count; ++i) p.domain[i] = {Rational(0), Rational(0)};
    // Ranging parameters: each in the table's order, at most four, its
    // range valid at both ends (so everywhere in it).
    if (node.contains("unbounded")) {
      p.unbounded = unbounded(node["unbounded"], path + "/unbounded");
      if (node.contains("gap_from")) fail(path + "/unbounded", "no open end where z holds a gap (gap_from)", node["unbounded"]);
    }
    if (node.contains("ranged")) {
      const std::string rp = path + "/ranged";
      const json& names = array(node["ranged"], rp, "an array of parameter names");
      if (names.size() > max_ranged_parameters) fail(rp, "at most 4 parameter names", node["ranged"]);
      for (std::size_t k = 0; k < names.size(); ++k) {
        const std::string ip = rp + "/" + std::to_string(k);
        const ParameterInfo* info = find_parameter(text(names[k], ip, "a parameter name"));
        if (!info || info->integer) fail(ip, "the name of a parameter that can range", names[k]);
        if (!p.ranged.empty() && !(p.ranged.back() < info->id))
          fail(ip, "parameter names in the table's order, each once", names[k]);
        p.ranged.push_back(info->id);
        const Range r = range(member(domain, dp, info->name, "a range {min, max}"), child_pointer(dp, info->name));
        for (const Rational& end : {r.lo, r.hi})
          if (auto expected = check_parameter(*info, end))
            throw InputError(doc.source, child_pointer(dp, info->name), *expected, to_exact_string(end));
        p.domain[static_cast<std::size_t>(first_parameter_var) + k] = r;
      }
    }
    // Nothing else in the domain: a parameter's range not listed in
    // "ranged" would be silently a claim about its one stored value.
    for (auto it = domain.begin(); it != domain.end(); ++it) {
      bool known = false;
      for (int i = 0; i < first_parameter_var; ++i) known = known || it.key() == var_name(static_cast<Var>(i));
      for (ParameterId id : p.ranged) known = known || it.key() == parameter_info(id).name;
      if (!known)
        throw InputError(doc.source, child_pointer(dp, it.key()),
                         "a variable's range, or the range of a parameter listed in \"ranged\"", "\"" + it.key() + "\"");
    }
    if (node.contains("gap_from")) {
      const std::string gp = path + "/gap_from";
      const std::string name = text(node["gap_from"], gp, "zeta or zeta_min");
      if (name != "zeta" && name != "zeta_min") fail(gp, "zeta or zeta_min", node["gap_from"]);
      p.gap_from = name == "zeta" ? ParameterId::zeta : ParameterId::zeta_min;
      p.z_range = range(member(node, path, "z_range", "a range {min, max}"), path + "/z_range");
    }
    return p;
  }

  Cover cover(const json& node, const std::string& path) const {
    Cover out;
    std::istringstream in(text(node, path, "a cover (text)"));
    std::string token;
    for (std::size_t index = 0; in >> token; ++index) {
      const std::string where = path + " (entry " + std::to_string(index) + ", \"" + token + "\")";
      CoverNode n;
      const auto colon = token.find(':');
      if (token.size() > 3 && token.compare(0, 2, "t{") == 0 && token.back() == '}') {
        n.kind = CoverNode::tangent;
        auto proof = std::make_shared<TangentProof>();
        std::istringstream fields(token.substr(2, token.size() - 3));
        std::string field;
        bool have_p = false, have_l = false, have_m = false;
        const char* expected = "a tangent leaf t{p=INDEX;l=LAMBDA;m=MU;VAR=VALUE;...} with exact numbers";
        while (std::getline(fields, field, ';')) {
          const auto eq = field.find('=');
          if (eq == std::string::npos) throw InputError(doc.source, where, expected, "\"" + field + "\"");
          const std::string key = field.substr(0, eq), value = field.substr(eq + 1);
          if (key == "p") {
            if (have_p) throw InputError(doc.source, where, expected, "\"" + field + "\" (p given twice)");
            char* end = nullptr;
            const long k = std::strtol(value.c_str(), &end, 10);
            if (value.empty() || *end != '\0' || k < -1 || k > 64) throw InputError(doc.source, where, expected, "\"" + field + "\"");
            proof->premise = static_cast<int>(k), have_p = true;
            continue;
          }
          const auto q = parse_rational(value);
          if (!q) throw InputError(doc.source, where, expected, "\"" + field + "\"");
          if ((key == "l" && have_l) || (key == "m" && have_m))
            throw InputError(doc.source, where, expected, "\"" + field + "\" (" + key + " given twice)");
          if (key == "l") proof->lambda = *q, have_l = true;
          else if (key == "m") proof->mu = *q, have_m = true;
          else {
            int var = -1;
            for (int i = 0; i < var_count; ++i)
              if (key == var_name(static_cast<Var>(i))) var = i;
            if (var < 0) throw InputError(doc.source, where, expected, "\"" + field + "\"");
            proof->at.push_back({var, *q});
          }
        }
        if (!have_p || !have_l || !have_m) throw InputError(doc.source, where, expected, "\"" + token + "\"");
        n.tangent_proof = std::move(proof);
      } else if (colon != std::string::npos) {
        n.kind = CoverNode::split;
        const std::string var = token.substr(0, colon);
        for (int i = 0; i < var_count; ++i)
          if (var == var_name(static_cast<Var>(i))) n.var = i;
        if (n.var < 0) throw InputError(doc.source, where, "a split VAR:CUT with a variable name", "\"" + var + "\"");
        const auto cut = parse_rational(token.substr(colon + 1));
        if (!cut) throw InputError(doc.source, where, "a split VAR:CUT with an exact number", "\"" + token.substr(colon + 1) + "\"");
        n.cut = *cut;
      } else if (token.size() == 1 && std::string("igbdu").find(token[0]) != std::string::npos) {
        n.kind = static_cast<CoverNode::Kind>(token[0]);
      } else {
        throw InputError(doc.source, where, "a split VAR:CUT or a leaf (i, g, b, d, u or t{...})", "\"" + token + "\"");
      }
      out.push_back(std::move(n));
    }
    return out;
  }

  check::QuestionProof question(const json& node, const std::string& path, std::string role) const {
    check::QuestionProof q;
    q.role = std::move(role);
    const std::string op = path + "/obligations";
    const json& obs = array(member(node, path, "obligations", "an array of obligations"), op, "an array of obligations");
    for (std::size_t i = 0; i < obs.size(); ++i) {
      const std::string ip = op + "/" + std::to_string(i);
      q.obligations.push_back({text(member(obs[i], ip, "name", "an obligation name"), ip + "/name"),
                               cover(member(obs[i], ip, "cover", "a cover"), ip + "/cover")});
    }
    return q;
  }

  unsigned count(const json& node, const std::string& path, const char* expected) const {
    if (!node.is_number_unsigned() || node.get<std::uint64_t>() > (1u << 20)) fail(path, expected, node);
    return node.get<unsigned>();
  }
  // A lead-in trace; with `tube`, from a segment of the equilibrium line
  // (v0 to v0_to).
  LeadIn lead_in(const json& l, const std::string& lp, bool tube) const {
    LeadIn lead;
    lead.v0 = number(member(l, lp, "v0", "a number"), lp + "/v0");
    if (tube) lead.v0_to = number(member(l, lp, "v0_to", "a number (the segment's end)"), lp + "/v0_to");
    else if (l.is_object() && l.contains("v0_to")) fail(lp + "/v0_to", "no segment end: a single lead-in starts at one state", l["v0_to"]);
    lead.z0 = number(member(l, lp, "z0", "a number"), lp + "/z0");
    lead.v_leader0 = number(member(l, lp, "v_leader0", "a number"), lp + "/v_leader0");
    lead.e = number(member(l, lp, "e", "a number"), lp + "/e");
    const json& steps = member(l, lp, "steps", "a step count");
    if (!steps.is_number_unsigned()) fail(lp + "/steps", "a step count", steps);
    lead.steps = steps.get<std::uint64_t>();
    const char* kinds = "\"interval\", \"qr\" or \"exact\"";
    const std::string a = text(member(l, lp, "arithmetic", kinds), lp + "/arithmetic");
    bool known = false;
    for (TraceArithmetic k : {TraceArithmetic::interval, TraceArithmetic::qr, TraceArithmetic::exact})
      if (a == to_string(k)) lead.arithmetic = k, known = true;
    if (!known) throw InputError(doc.source, lp + "/arithmetic", kinds, "\"" + a + "\"");
    return lead;
  }
  check::GridProof grid(const json& node, const std::string& path) const {
    check::GridProof g;
    const std::string rp = path + "/region", op = path + "/origin", wp = path + "/width", cp = path + "/cells";
    const json& region = member(node, path, "region", "the region {v, z}");
    g.v = range(member(region, rp, "v", "a range"), rp + "/v");
    g.z = range(member(region, rp, "z", "a range"), rp + "/z");
    const json& origin = member(node, path, "origin", "the grid's origin {v, z}");
    g.origin_v = number(member(origin, op, "v", "a number"), op + "/v");
    g.origin_z = number(member(origin, op, "z", "a number"), op + "/z");
    const json& width = member(node, path, "width", "the coarse cells' widths {v, z}");
    g.width_v = number(member(width, wp, "v", "a number"), wp + "/v");
    g.width_z = number(member(width, wp, "z", "a number"), wp + "/z");
    const json& cells = member(node, path, "cells", "the coarse cells per side {v, z}");
    g.cells_v = count(member(cells, cp, "v", "a count"), cp + "/v", "a count of at most 2^20");
    g.cells_z = count(member(cells, cp, "z", "a count"), cp + "/z", "a count of at most 2^20");
    g.tree = text(member(node, path, "tree", "the partition's tree"), path + "/tree");
    if (node.contains("leader")) g.leader = range(node["leader"], path + "/leader");
    // The leader's speed as a dimension: all four members, or none.
    if (region.contains("v_leader") || origin.contains("v_leader") || width.contains("v_leader") ||
        cells.contains("v_leader")) {
      check::GridProof::LeaderAxis l;
      l.region = range(member(region, rp, "v_leader", "a range (the grid has a leader dimension)"), rp + "/v_leader");
      l.origin = number(member(origin, op, "v_leader", "a number (the grid has a leader dimension)"), op + "/v_leader");
      l.width = number(member(width, wp, "v_leader", "a number (the grid has a leader dimension)"), wp + "/v_leader");
      l.cells = count(member(cells, cp, "v_leader", "a count (the grid has a leader dimension)"), cp + "/v_leader",
                      "a count of at most 2^20");
      if (g.leader) fail(path + "/leader", "no leader range: the grid has a leader dimension", node["leader"]);
      g.leader_axis = l;
    }
    if (node.contains("lead_in")) g.lead_in = lead_in(node["lead_in"], path + "/lead_in", false);
    if (node.contains("lead_ins")) {
      const std::string lp = path + "/lead_ins";
      const json& list = node["lead_ins"];
      if (!list.is_array() || list.empty()) fail(lp, "a non-empty array of lead-in tubes", list);
      if (g.lead_in) fail(lp, "no tubes beside a single lead-in trace (lead_in)", list);
      for (std::size_t k = 0; k < list.size(); ++k) g.lead_ins.push_back(lead_in(list[k], lp + "/" + std::to_string(k), true));
    }
    return g;
  }
  Unbounded unbounded(const json& node, const std::string& path) const {
    Unbounded u;
    if (!node.is_object()) fail(path, "an object of v and z, each [\"below\"], [\"above\"] or both", node);
    for (const auto& [key, value] : node.items()) {
      const std::string at = path + "/" + key;
      if (key != "v" && key != "z") fail(at, "v or z (only they may reach to infinity)", json(key));
      const auto k = static_cast<std::size_t>(key == "v" ? Var::v : Var::z);
      const json& ends = array(value, at, "an array of \"below\" and \"above\"");
      for (std::size_t i = 0; i < ends.size(); ++i) {
        const std::string end = text(ends[i], at + "/" + std::to_string(i));
        if (end == "below") u.below[k] = true;
        else if (end == "above") u.above[k] = true;
        else fail(at + "/" + std::to_string(i), "\"below\" or \"above\"", ends[i]);
      }
    }
    return u;
  }
  InitialSet initial(const json& node, const std::string& path) const {
    InitialSet s;
    const std::string kind = text(member(node, path, "kind", "box, equilibrium or premises"), path + "/kind");
    bool found = false;
    for (InitialKind k : {InitialKind::box, InitialKind::equilibrium, InitialKind::premises})
      if (kind == to_string(k)) s.kind = k, found = true;
    if (!found) throw InputError(doc.source, path + "/kind", "box, equilibrium or premises", "\"" + kind + "\"");
    if (s.kind != InitialKind::premises) s.v = range(member(node, path, "v", "a range {min, max}"), path + "/v");
    if (s.kind == InitialKind::box) s.z = range(member(node, path, "z", "a range {min, max}"), path + "/z");
    if (s.kind == InitialKind::equilibrium && node.contains("z")) s.z = range(node["z"], path + "/z");
    if (node.contains("v_leader")) s.v_leader = range(node["v_leader"], path + "/v_leader");
    return s;
  }

  std::vector<Template> templates(const json& node, const std::string& path) const {
    std::vector<Template> out;
    const json& a = array(node, path, "an array of templates");
    for (std::size_t i = 0; i < a.size(); ++i) out.push_back(one_template(a, i, path + "/" + std::to_string(i)));
    return out;
  }
  // The template a[i] (a: an array, or the object itself with i = npos).
  Template one_template(const json& a_or_object, std::size_t index, const std::string& ip) const {
    const bool alone = index == std::string::npos;
    std::vector<json> hold;
    if (alone) hold.push_back(a_or_object);
    const std::vector<json>& a = alone ? hold : a_or_object.get_ref<const json::array_t&>();
    const std::size_t i = alone ? 0 : index;
    {
      Template t;
      const std::string kind = text(member(a[i], ip, "kind", "a template kind"), ip + "/kind");
      bool found = false;
      for (Template::Kind k : {Template::time_gap, Template::stopping_distance, Template::braking_envelope, Template::closing,
                               Template::desired_gap, Template::energy})
        if (kind == template_kind(k)) t.kind = k, found = true;
      if (!found)
        throw InputError(doc.source, ip + "/kind", "time_gap, stopping_distance, braking_envelope, closing, desired_gap or energy",
                         "\"" + kind + "\"");
      for (const auto& [key, value] : a[i].items())
        if (key != "kind" && !(key == "b" && t.kind == Template::braking_envelope) &&
            !(key == "reaction_less_step" && t.kind == Template::stopping_distance) &&
            !(key == "k" && t.kind == Template::desired_gap) &&
            !((key == "level" || key == "tilt") && t.kind == Template::energy))
          throw InputError(doc.source, ip + "/" + key,
                           t.kind == Template::braking_envelope    ? "only kind and b"
                           : t.kind == Template::stopping_distance ? "only kind and reaction_less_step"
                           : t.kind == Template::desired_gap       ? "only kind and k"
                           : t.kind == Template::energy            ? "only kind, level and tilt"
                                                                   : "only kind (a b belongs to a braking envelope)",
                           "\"" + key + "\"");
      if (t.kind == Template::desired_gap) {
        t.k = number(member(a[i], ip, "k", "the desired gap's scale, in (0, 1]"), ip + "/k");
        if (!(Rational(0) < t.k) || Rational(1) < t.k) throw InputError(doc.source, ip + "/k", "a scale in (0, 1]", to_exact_string(t.k));
      }
      if (t.kind == Template::energy) {
        t.level = number(member(a[i], ip, "level", "the energy's level, m"), ip + "/level");
        if (a[i].contains("tilt")) t.tilt = number(a[i]["tilt"], ip + "/tilt");
        if (t.tilt < Rational(0)) throw InputError(doc.source, ip + "/tilt", "a tilt >= 0", to_exact_string(t.tilt));
      }
      if (t.kind == Template::stopping_distance && a[i].contains("reaction_less_step")) {
        const std::string name = text(a[i]["reaction_less_step"], ip + "/reaction_less_step");
        if (name == "tau_1") t.reaction_of = ParameterId::tau_1;
        else if (name == "tau_reaction") t.reaction_of = ParameterId::tau_reaction;
        else throw InputError(doc.source, ip + "/reaction_less_step", "tau_1 or tau_reaction", "\"" + name + "\"");
      }
      if (t.kind == Template::braking_envelope && a[i].is_object() && a[i].contains("b") && a[i]["b"] == "beta") {
        t.b_is_beta = true;  // the envelope follows the parameter beta
      } else if (t.kind == Template::braking_envelope) {
        t.b = number(member(a[i], ip, "b", "a deceleration, m/s^2"), ip + "/b");
        if (!(Rational(0) < t.b)) throw InputError(doc.source, ip + "/b", "a positive deceleration", to_exact_string(t.b));
      }
      return t;
    }
  }
};

std::string names_text(const std::vector<PrincipleId>& ids) {
  std::string out;
  for (PrincipleId id : ids) out += std::string(out.empty() ? "" : ", ") + principle_info(id).name;
  return "[" + out + "]";
}

bool same_range(const Range& a, const Range& b) { return a.lo == b.lo && a.hi == b.hi; }
std::string range_text(const Range& r) { return "[" + to_exact_string(r.lo) + ", " + to_exact_string(r.hi) + "]"; }

}  // namespace

json diagram_certificate_to_json(const std::string& spec_name, const check::DiagramClaim& claim) {
  json params = json::object();
  for (const auto& info : parameter_table()) params[info.name] = to_exact_string(claim.parameters[info.id]);
  json out = {{"format", format_name},
              {"version", format_version},
              {"tool", std::string("cfcert ") + CFCERT_VERSION},
              {"spec", spec_name},
              {"principles", json::array()},
              {"diagram",
               {{"model", model_info(claim.model, claim.parameters).name},
                {"parameters", params},
                {"e", to_exact_string(claim.e)},
                {"z", range_json(claim.z)},
                {"at_zero", cover_to_text(claim.cover.at_zero)},
                {"at_mu", cover_to_text(claim.cover.at_mu)},
                {"unique", cover_to_text(claim.cover.unique)}}}};
  add_custom_model_fields(out["diagram"], claim.parameters);
  return out;
}

std::string cover_to_text(const Cover& cover) {
  std::string out;
  for (const auto& n : cover) {
    if (!out.empty()) out += ' ';
    if (n.kind == CoverNode::split) {
      out += std::string(var_name(static_cast<Var>(n.var))) + ":" + to_exact_string(n.cut);
    } else if (n.kind == CoverNode::tangent && n.tangent_proof) {
      // t{p=PREMISE;l=LAMBDA;m=MU;VAR=VALUE;...}
      const TangentProof& t = *n.tangent_proof;
      out += "t{p=" + std::to_string(t.premise) + ";l=" + to_exact_string(t.lambda) + ";m=" + to_exact_string(t.mu);
      for (const auto& [var, value] : t.at) out += ";" + std::string(var_name(static_cast<Var>(var))) + "=" + to_exact_string(value);
      out += "}";
    } else {
      out += static_cast<char>(n.kind);
    }
  }
  return out;
}

namespace {
json initial_json(const InitialSet& initial) {
  json init = {{"kind", to_string(initial.kind)}};
  if (initial.kind != InitialKind::premises) init["v"] = range_json(initial.v);
  if (initial.kind == InitialKind::box) init["z"] = range_json(initial.z);
  if (initial.kind != InitialKind::premises && initial.v_leader) init["v_leader"] = range_json(*initial.v_leader);
  return init;
}
std::string exact_double_text(double d) { return to_exact_string(rational_from_double(d)); }
json grid_json(const AllTimeResult& a) {
  const GridResult& g = *a.grid;
  json out = {{"region", {{"v", range_json(g.v)}, {"z", range_json(g.z)}}},
              {"origin", {{"v", exact_double_text(g.origin_v)}, {"z", exact_double_text(g.origin_z)}}},
              {"width", {{"v", exact_double_text(g.width_v)}, {"z", exact_double_text(g.width_z)}}},
              {"cells", {{"v", g.cells_v}, {"z", g.cells_z}}},
              {"tree", g.tree}};
  if (g.leader_axis) {
    out["region"]["v_leader"] = range_json(*g.leader);
    out["origin"]["v_leader"] = exact_double_text(g.origin_l);
    out["width"]["v_leader"] = exact_double_text(g.width_l);
    out["cells"]["v_leader"] = g.cells_l;
  } else if (g.leader) {
    out["leader"] = range_json(*g.leader);
  }
  auto lead_json = [](const LeadIn& l) {
    json j = {{"v0", to_exact_string(l.v0)},
              {"z0", to_exact_string(l.z0)},
              {"v_leader0", to_exact_string(l.v_leader0)},
              {"e", to_exact_string(l.e)},
              {"steps", l.steps},
              {"arithmetic", to_string(l.arithmetic)}};
    if (l.v0_to) j["v0_to"] = to_exact_string(*l.v0_to);
    return j;
  };
  if (a.lead_in) out["lead_in"] = lead_json(*a.lead_in);
  if (!a.tubes.empty()) {
    out["lead_ins"] = json::array();
    for (const LeadIn& l : a.tubes) out["lead_ins"].push_back(lead_json(l));
  }
  return out;
}
}  // namespace

json certificate_to_json(const std::string& spec_name, const std::vector<CertifyProblem>& problems,
                         const std::vector<CertifyResult>& results, const std::optional<InitialSet>& initial,
                         const std::vector<AllTimeReport>& all_time) {
  json principles = json::array();
  for (std::size_t i = 0; i < problems.size() && i < results.size(); ++i) {
    const CertifyProblem& p = problems[i];
    json entry = {{"principle", principle_info(p.principle).name}, {"problem", problem_json(p)}};
    if (has_covers(results[i])) entry["one_step"] = question_json(results[i]);
    if (initial && i < all_time.size() && all_time[i].result.verdict == Verdict::certified &&
        all_time[i].result.method == "defined everywhere") {
      entry["all_time"] = {{"initial", initial_json(*initial)}, {"defined_everywhere", true}};
    } else if (initial && i < all_time.size() && all_time[i].result.verdict == Verdict::certified && all_time[i].result.grid) {
      entry["all_time"] = {{"initial", initial_json(*initial)}, {"grid", grid_json(all_time[i].result)}};
    } else if (initial && i < all_time.size() && all_time[i].result.verdict == Verdict::certified) {
      const AllTimeResult& a = all_time[i].result;
      bool complete = !a.proofs.empty();
      for (const auto& r : a.proofs) complete = complete && has_covers(r);
      if (complete) {
        json templates = json::array();
        for (const auto& t : a.templates) {
          json tj = {{"kind", template_kind(t.kind)}};
          if (t.kind == Template::braking_envelope) tj["b"] = t.b_is_beta ? std::string("beta") : to_exact_string(t.b);
          if (t.reaction_of) tj["reaction_less_step"] = parameter_info(*t.reaction_of).name;
          template_values_json(t, tj);
          templates.push_back(tj);
        }
        json questions = json::array();
        const auto roles = invariant_questions(p, *initial, a.invariant_premises, a.templates, a.reached_after, a.relaxed, a.core);
        for (std::size_t q = 0; q < a.proofs.size() && q < roles.size(); ++q) {
          json qj = question_json(a.proofs[q]);
          qj["role"] = roles[q].role;
          questions.push_back(std::move(qj));
        }
        json invariant = {{"premises", names_json(a.invariant_premises)}, {"templates", templates}};
        if (a.reached_after) invariant["reached_after"] = a.reached_after;
        if (a.relaxed.any()) invariant["unbounded"] = unbounded_json(a.relaxed);
        if (a.core) {
          json lj = {{"kind", template_kind(a.core->level_set.kind)}};
          template_values_json(a.core->level_set, lj);
          invariant["core"] = {{"level_set", lj},
                               {"v", {{"min", to_exact_string(a.core->v.lo)}, {"max", to_exact_string(a.core->v.hi)}}},
                               {"z", {{"min", to_exact_string(a.core->z.lo)}, {"max", to_exact_string(a.core->z.hi)}}}};
        }
        entry["all_time"] = {{"initial", initial_json(*initial)}, {"invariant", invariant}, {"questions", questions}};
      }
    }
    if (entry.contains("one_step") || entry.contains("all_time")) principles.push_back(std::move(entry));
  }
  return {{"format", format_name},
          {"version", format_version},
          {"tool", std::string("cfcert ") + CFCERT_VERSION},
          {"spec", spec_name},
          {"principles", principles}};
}

CertificateFile read_certificate_file(const std::string& path) { return parse_certificate(read_exact_json_file(path)); }

CertificateFile parse_certificate(const ExactJson& doc) {
  const Reader r{doc};
  CertificateFile out;
  out.source = doc.source;
  const json& root = doc.value;
  const std::string format = r.text(r.member(root, "", "format", "\"cfcert-certificate\""), "/format");
  if (format != format_name) throw InputError(doc.source, "/format", "\"cfcert-certificate\"", "\"" + format + "\"");
  const json& version = r.member(root, "", "version", "a format version");
  if (!version.is_number_integer() || version.get<int>() != format_version)
    r.fail("/version", "format version " + std::to_string(format_version), version);
  if (root.contains("spec")) out.spec = r.text(root["spec"], "/spec");
  const json& principles = r.array(r.member(root, "", "principles", "an array of principle entries"), "/principles",
                                   "an array of principle entries");
  for (std::size_t i = 0; i < principles.size(); ++i) {
    const std::string ip = "/principles/" + std::to_string(i);
    const json& e = principles[i];
    check::PrincipleClaim c;
    const PrincipleId id = parse_principle_name(doc.source, ip + "/principle",
                                                r.text(r.member(e, ip, "principle", "a principle name"), ip + "/principle"));
    c.problem = r.problem(r.member(e, ip, "problem", "the principle's problem"), ip + "/problem", id);
    if (e.contains("one_step")) c.one_step = r.question(e["one_step"], ip + "/one_step", "one_step");
    if (e.contains("all_time")) {
      const std::string ap = ip + "/all_time";
      const json& a = e["all_time"];
      check::PrincipleClaim::AllTime at;
      at.initial = r.initial(r.member(a, ap, "initial", "an initial set"), ap + "/initial");
      if (a.contains("defined_everywhere")) {
        const json& d = a["defined_everywhere"];
        if (!d.is_boolean() || !d.get<bool>()) r.fail(ap + "/defined_everywhere", "true", d);
        at.defined_everywhere = true;
        c.all_time = std::move(at);
        out.claims.push_back(std::move(c));
        continue;
      }
      if (a.contains("grid")) {
        at.grid = r.grid(a["grid"], ap + "/grid");
        c.all_time = std::move(at);
        out.claims.push_back(std::move(c));
        continue;
      }
      const std::string inv = ap + "/invariant";
      const json& invariant = r.member(a, ap, "invariant", "the invariant {premises, templates}");
      at.premises = r.principles(r.member(invariant, inv, "premises", "an array of principle names"), inv + "/premises", true);
      at.templates = r.templates(r.member(invariant, inv, "templates", "an array of templates"), inv + "/templates");
      for (const auto& [key, value] : invariant.items())
        if (key != "premises" && key != "templates" && key != "reached_after" && key != "unbounded" && key != "core")
          r.fail(inv + "/" + key, "only premises, templates, reached_after, unbounded and core", json(key));
      if (invariant.contains("core")) {
        const std::string cp = inv + "/core";
        const json& core = invariant["core"];
        if (!core.is_object()) r.fail(cp, "a core {level_set, v, z}", core);
        for (const auto& [key, value] : core.items())
          if (key != "level_set" && key != "v" && key != "z") r.fail(cp + "/" + key, "only level_set, v and z", json(key));
        Core c;
        const json& level = r.member(core, cp, "level_set", "an energy template");
        if (!level.is_object()) r.fail(cp + "/level_set", "an energy template {kind, level, tilt}", level);
        if (!level.contains("kind") || level["kind"] != "energy") r.fail(cp + "/level_set/kind", "\"energy\"", level.contains("kind") ? level["kind"] : json());
        c.level_set = r.one_template(level, std::string::npos, cp + "/level_set");
        if (c.level_set.kind != Template::energy) r.fail(cp + "/level_set/kind", "energy", core["level_set"]["kind"]);
        c.v = r.range(r.member(core, cp, "v", "a range {min, max}"), cp + "/v");
        c.z = r.range(r.member(core, cp, "z", "a range {min, max}"), cp + "/z");
        at.core = c;
      }
      if (invariant.contains("unbounded")) at.relaxed = r.unbounded(invariant["unbounded"], inv + "/unbounded");
      if (invariant.contains("reached_after")) {
        const json& k = invariant["reached_after"];
        if (!k.is_number_unsigned() || k.get<unsigned>() > 1) r.fail(inv + "/reached_after", "0 or 1 (steps before the invariant holds)", k);
        at.reached_after = k.get<unsigned>();
        if (at.reached_after == 1 && at.initial.kind == InitialKind::premises)
          r.fail(inv + "/reached_after", "0 for an initial set of premises (it is the invariant's own set)", k);
      }
      const std::string qp = ap + "/questions";
      const json& qs = r.array(r.member(a, ap, "questions", "an array of questions"), qp, "an array of questions");
      for (std::size_t q = 0; q < qs.size(); ++q) {
        const std::string p = qp + "/" + std::to_string(q);
        at.questions.push_back(r.question(qs[q], p, r.text(r.member(qs[q], p, "role", "a question role"), p + "/role")));
      }
      c.all_time = std::move(at);
    }
    if (!c.one_step && !c.all_time) throw InputError(doc.source, ip, "a one_step or an all_time proof", "neither");
    out.claims.push_back(std::move(c));
  }
  if (root.contains("diagram")) {
    const json& d = root["diagram"];
    const std::string dp = "/diagram";
    check::DiagramClaim c;
    c.model = r.model(r.member(d, dp, "model", "a model name"), dp + "/model");
    c.parameters = r.parameters(r.member(d, dp, "parameters", "an object of every parameter"), dp + "/parameters");
    if (c.model == ModelId::custom) r.custom_model(d, dp, c.parameters);
    else refuse_definition_beside_builtin(r.doc, d, dp);
    c.e = r.number(r.member(d, dp, "e", "the step, s"), dp + "/e");
    c.z = r.range(r.member(d, dp, "z", "the spacings {min, max}, m"), dp + "/z");
    c.cover.at_zero = r.cover(r.member(d, dp, "at_zero", "a cover"), dp + "/at_zero");
    c.cover.at_mu = r.cover(r.member(d, dp, "at_mu", "a cover"), dp + "/at_mu");
    c.cover.unique = r.cover(r.member(d, dp, "unique", "a cover"), dp + "/unique");
    out.diagram = std::move(c);
  }
  return out;
}

std::string certificate_missing(const CertificateFile& certificate, const Spec& spec) {
  if (spec.diagram) {
    const Rational zeta = spec.parameters[ParameterId::zeta];
    if (!certificate.diagram) return "the fundamental diagram is not proved";
    const Range& z = certificate.diagram->z;
    if (zeta < z.lo || z.hi < spec.diagram->z_max)
      return "the fundamental diagram is proved for z in [" + to_exact_string(z.lo) + ", " + to_exact_string(z.hi) +
             "] m, not for all of [" + to_exact_string(zeta) + ", " + to_exact_string(spec.diagram->z_max) + "] m";
    // A diagram spec asks for principles only where it selects them.
    if (spec.principles.empty()) return {};
  }
  for (const auto& p : certify_problems(spec)) {
    const char* name = principle_info(p.principle).name;
    const check::PrincipleClaim* c = nullptr;
    for (const auto& claim : certificate.claims)
      if (claim.problem.principle == p.principle) c = &claim;
    if (spec.initial ? !c || !c->all_time : !c || !c->one_step)
      return std::string(name) + (spec.initial ? " is not proved for all time" : " is not proved one step ahead");
  }
  return {};
}

namespace {
// A custom model that is not the spec's (another formula, other values of
// its own parameters).
std::optional<std::string> custom_drift(const ParameterSet& a, const ParameterSet& s, const std::string& at) {
  const CustomModel *x = a.custom(), *y = s.custom();
  if (!x && !y) return std::nullopt;
  if (!x || !y || x->canonical != y->canonical)
    return at + "/model_definition: the certificate's model (SHA-256 " + (x ? x->hash : "none") +
           ") is not the spec's (SHA-256 " + (y ? y->hash : "none") + ")";
  for (std::size_t i = 0; i < x->source.parameters.size(); ++i)
    if (a.own()[i] != s.own()[i])
      return at + "/model_parameters/" + x->source.parameters[i].name + ": the certificate has " +
             to_exact_string(a.own()[i]) + ", the spec " + to_exact_string(s.own()[i]);
  return std::nullopt;
}
}  // namespace

std::string certificate_drift(const CertificateFile& certificate, const Spec& spec) {
  if (const auto& d = certificate.diagram) {
    if (d->model != spec.model)
      return "/diagram/model: the certificate has " + std::string(model_info(d->model, d->parameters).name) + ", the spec " +
             model_info(spec.model, spec.parameters).name;
    if (auto drift = custom_drift(d->parameters, spec.parameters, "/diagram")) return *drift;
    for (const auto& info : parameter_table())
      if (d->parameters[info.id] != spec.parameters[info.id])
        return std::string("/diagram/parameters/") + info.name + ": the certificate has " +
               to_exact_string(d->parameters[info.id]) + ", the spec " + to_exact_string(spec.parameters[info.id]);
    if (d->e != single_step(spec))
      return "/diagram/e: the certificate has " + to_exact_string(d->e) + ", the spec " + to_exact_string(single_step(spec));
  }
  if (certificate.claims.empty()) return {};
  const std::vector<CertifyProblem> problems = certify_problems(spec);
  for (std::size_t i = 0; i < certificate.claims.size(); ++i) {
    const check::PrincipleClaim& c = certificate.claims[i];
    const std::string ip = "/principles/" + std::to_string(i);
    const std::string name = principle_info(c.problem.principle).name;
    const CertifyProblem* s = nullptr;
    for (const auto& p : problems)
      if (p.principle == c.problem.principle) s = &p;
    if (!s) return ip + ": the spec does not select " + name;
    const std::string pp = ip + "/problem";
    const CertifyProblem& a = c.problem;
    if (a.model != s->model)
      return pp + "/model: the certificate has " + model_info(a.model, a.parameters).name + ", the spec " + model_info(s->model, s->parameters).name;
    if (auto d = custom_drift(a.parameters, s->parameters, pp)) return *d;
    for (const auto& info : parameter_table())
      if (a.parameters[info.id] != s->parameters[info.id])
        return pp + "/parameters/" + info.name + ": the certificate has " + to_exact_string(a.parameters[info.id]) +
               ", the spec " + to_exact_string(s->parameters[info.id]);
    if (leader_to_json(a.leader) != leader_to_json(s->leader))
      return pp + "/leader: the certificate has " + leader_to_json(a.leader).dump() + ", the spec " +
             leader_to_json(s->leader).dump();
    if (a.premises != s->premises)
      return pp + "/premises: the certificate has " + names_text(a.premises) + ", the spec " + names_text(s->premises);
    if (a.principle == PrincipleId::maximum_speed &&
        a.options.maximum_speed_constraints != s->options.maximum_speed_constraints)
      return pp + "/constraints: the certificate has " + names_text(a.options.maximum_speed_constraints) +
             ", the spec " + names_text(s->options.maximum_speed_constraints);
    auto ranged_text = [](const CertifyProblem& q) {
      std::string out;
      for (ParameterId id : q.ranged) out += std::string(out.empty() ? "" : ", ") + parameter_info(id).name;
      return out.empty() ? std::string("none") : out;
    };
    if (a.ranged != s->ranged)
      return pp + "/ranged: the certificate has " + ranged_text(a) + ", the spec " + ranged_text(*s);
    if (a.gap_from != s->gap_from || (a.gap_from && !same_range(a.z_range, s->z_range)))
      return pp + "/gap_from: the certificate and the spec differ";
    for (int v = 0; v < var_count; ++v)
      if (!same_range(a.domain[v], s->domain[v]))
        return pp + "/domain/" + variable_name(a, v) + ": the certificate has " + range_text(a.domain[v]) +
               ", the spec " + range_text(s->domain[v]);
    if (a.unbounded.below != s->unbounded.below || a.unbounded.above != s->unbounded.above)
      return pp + "/unbounded: the certificate's open ends of the domain and the spec's differ";
    if (c.all_time) {
      const std::string ap = ip + "/all_time/initial";
      if (!spec.initial) return ap + ": the spec has no initial set";
      const InitialSet& x = c.all_time->initial;
      const InitialSet& y = *spec.initial;
      if (x.kind != y.kind)
        return ap + "/kind: the certificate has " + to_string(x.kind) + ", the spec " + to_string(y.kind);
      if (x.kind != InitialKind::premises && !same_range(x.v, y.v))
        return ap + "/v: the certificate has " + range_text(x.v) + ", the spec " + range_text(y.v);
      if (x.kind == InitialKind::box && !same_range(x.z, y.z))
        return ap + "/z: the certificate has " + range_text(x.z) + ", the spec " + range_text(y.z);
      if (x.kind != InitialKind::premises && (x.v_leader.has_value() != y.v_leader.has_value() ||
                                             (x.v_leader && !same_range(*x.v_leader, *y.v_leader))))
        return ap + "/v_leader: the certificate and the spec differ";
    }
  }
  return {};
}

void restate_from_spec(CertificateFile& certificate, const Spec& spec) {
  const std::vector<CertifyProblem> problems = certify_problems(spec);
  for (auto& claim : certificate.claims) {
    bool found = false;
    for (const auto& p : problems)
      if (p.principle == claim.problem.principle) claim.problem = p, found = true;
    if (!found) throw std::invalid_argument("the spec does not select " + std::string(principle_info(claim.problem.principle).name));
    if (claim.all_time) {
      if (!spec.initial) throw std::invalid_argument("the spec has no initial set");
      claim.all_time->initial = *spec.initial;
    }
  }
  if (auto& d = certificate.diagram) {
    d->model = spec.model;
    d->parameters = spec.parameters;
    d->e = single_step(spec);
  }
}

}  // namespace cfcert
