#include "cfcert/engine/audit.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>
#include <unordered_map>

#include "cfcert/number/interval.hpp"
#include "cfcert/number/rational_interval.hpp"

namespace cfcert {

const std::vector<PrincipleId>& audited_principles() {
  static const std::vector<PrincipleId> ids = {
      PrincipleId::comfort_jam_spacing,    PrincipleId::minimum_jam_spacing,  PrincipleId::forward_travel,
      PrincipleId::speed_limit,            PrincipleId::minimum_time_gap,     PrincipleId::bounded_acceleration,
      PrincipleId::bounded_deceleration,   PrincipleId::safe_stopping_distance, PrincipleId::bounded_jerk};
  return ids;
}

const char* observed_formula(PrincipleId id) {
  switch (id) {
    case PrincipleId::comfort_jam_spacing: return "z(t) >= zeta at every output step";
    case PrincipleId::minimum_jam_spacing: return "z(t) >= zeta' at every output step";
    case PrincipleId::forward_travel: return "v(t) >= 0 at every output step";
    case PrincipleId::speed_limit: return "v(t) <= mu at every output step";
    case PrincipleId::safe_stopping_distance:
      return "clearance(t) > B(v(t)) => v(t+e) >= v(t), and clearance(t) >= B(v(t)) => clearance(t+e) >= B(v(t+e)), "
             "over consecutive steps";
    default: return principle_info(id).formula;
  }
}

void assign_leaders(std::vector<ObservedVehicle>& vehicles) {
  std::vector<std::pair<double, std::size_t>> order;
  std::unordered_map<std::string, std::vector<std::pair<double, std::size_t>>> lanes;
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    lanes[vehicles[i].lane].push_back({std::strtod(vehicles[i].position.c_str(), nullptr), i});
  for (auto& [lane, list] : lanes) {
    std::sort(list.begin(), list.end(), [&](const auto& a, const auto& b) {
      return a.first != b.first ? a.first < b.first : vehicles[a.second].id < vehicles[b.second].id;
    });
    for (std::size_t k = 0; k < list.size(); ++k)
      vehicles[list[k].second].leader = k + 1 < list.size() ? vehicles[list[k + 1].second].id : std::string();
  }
}

bool is_decimal_text(const std::string& text) {
  std::size_t i = 0, digits = 0;
  if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
  bool point = false;
  for (; i < text.size(); ++i) {
    const char c = text[i];
    if (c >= '0' && c <= '9') ++digits;
    else if (c == '.' && !point) point = true;
    else return false;
  }
  return digits > 0;
}

namespace {

// A recorded decimal: its text (for the exact path) and the tightest
// interval of doubles around it (strtod rounds to nearest, so the value
// lies within one double either side).
struct Recorded {
  std::string text;
  FastInterval value{0};
};

Recorded record(const std::string& text) {
  if (!is_decimal_text(text)) throw std::invalid_argument("not a decimal number such as 12.5: \"" + text + "\"");
  const double d = std::strtod(text.c_str(), nullptr);
  if (!std::isfinite(d)) throw std::invalid_argument("a number too large: \"" + text + "\"");
  // A whole number (SUMO's "0.000000" at rest) below 2^53 is a double exactly.
  const auto point = text.find('.');
  const bool whole = text.find_first_of("eE") == std::string::npos && std::fabs(d) < 9007199254740992.0 &&
                     (point == std::string::npos || text.find_first_not_of('0', point + 1) == std::string::npos);
  if (whole) return {text, FastInterval(d)};
  return {text, FastInterval(std::nextafter(d, -HUGE_VAL), std::nextafter(d, HUGE_VAL))};
}

Rational exact(const Recorded& r) {
  const auto q = parse_rational(r.text);
  if (!q) throw std::invalid_argument("not a decimal number: \"" + r.text + "\"");
  return *q;
}

// A vehicle at one step, behind its leader (if any).
struct Seen {
  std::size_t step = 0;
  Recorded time, v, x;
  std::string leader;
  bool followed = false;
  Recorded x_leader, v_leader;
};

// The numbers a principle's margin reads, on one number type.
template <class N> struct Window {
  N e, v0, v1, v2;     // v at steps k, k+1, k+2 (k+2 for jerk only), m/s
  N z0, z1;            // spacing at k, k+1, m
  N vl0, vl1;          // leader speed at k, k+1, m/s
  bool steady = false;  // v at k+1 recorded as at k: v1 - v0 is 0 exactly
};

// Margins (>= 0 where the principle holds) of one principle, and whether
// each obligation's premises hold; `span` the steps it reads: 1 (the state
// at k), 2 (k -> k+1) or 3 (k -> k+2).
template <class N> struct Margin {
  Tri premise{true};
  N margin{0};
};
// At most two obligations per principle: no allocation per step.
template <class N> struct Margins {
  std::array<Margin<N>, 2> item;
  std::size_t size = 0;
  const Margin<N>* begin() const { return item.data(); }
  const Margin<N>* end() const { return item.data() + size; }
};

template <class N> Margins<N> margins(PrincipleId id, const Params<N>& p, const Window<N>& w) {
  using namespace principle_detail;
  const Tri yes(true);
  const auto one = [](Tri t, N m) {
    Margins<N> r;
    r.item[0] = {t, m};
    r.size = 1;
    return r;
  };
  const auto two = [](Tri t, N m, Tri u, N n) {
    Margins<N> r;
    r.item[0] = {t, m};
    r.item[1] = {u, n};
    r.size = 2;
    return r;
  };
  switch (id) {
    case PrincipleId::comfort_jam_spacing: return one(yes, w.z0 - p.zeta);
    case PrincipleId::minimum_jam_spacing: return one(yes, w.z0 - p.zeta_min);
    case PrincipleId::forward_travel: return one(yes, w.v0);
    case PrincipleId::speed_limit: return one(yes, p.mu - w.v0);
    case PrincipleId::minimum_time_gap: return one(yes, (w.z0 - p.zeta) / p.tau - w.v1);
    case PrincipleId::bounded_acceleration: return one(yes, w.v0 + w.e * p.alpha * (N(1) - w.v0 / p.mu) - w.v1);
    case PrincipleId::bounded_deceleration: return one(yes, w.v1 - (w.v0 - w.e * p.beta));
    case PrincipleId::safe_stopping_distance: {
      const State<N> now{w.v0, w.z0, w.vl0}, next{w.v1, w.z1, w.vl1};
      const N c = clearance(p, now), b = stopping_distance(p, w.v0);
      return two(Tri(c > b), w.steady ? N(0) : w.v1 - w.v0, Tri(c >= b),
                 clearance(p, next) - stopping_distance(p, w.v1));
    }
    case PrincipleId::bounded_jerk: {
      const N second = w.v2 - N(2) * w.v1 + w.v0, bound = w.e * w.e * p.jerk_max;
      return two(yes, bound - second, yes, second + bound);
    }
    default: return Margins<N>{};
  }
}

int span(PrincipleId id) {
  switch (id) {
    case PrincipleId::comfort_jam_spacing:
    case PrincipleId::minimum_jam_spacing:
    case PrincipleId::forward_travel:
    case PrincipleId::speed_limit: return 1;
    case PrincipleId::bounded_jerk: return 3;
    default: return 2;
  }
}

bool needs_leader(PrincipleId id) {
  return id != PrincipleId::forward_travel && id != PrincipleId::speed_limit && id != PrincipleId::bounded_acceleration &&
         id != PrincipleId::bounded_deceleration && id != PrincipleId::bounded_jerk;
}

}  // namespace

// The steps a principle reads, oldest first.
struct Span {
  std::array<const Seen*, 3> at{};
  std::size_t size = 0;
  const Seen* operator[](std::size_t k) const { return at[k]; }
  const Seen* front() const { return at[0]; }
};

// The window's numbers on one number type: FastInterval from each
// recorded value's enclosure, RationalInterval from its decimal exactly.
template <class N> Window<N> window_of(const Span& window) {
  const auto lift = [](const Recorded& r) {
    if constexpr (std::is_same_v<N, RationalInterval>) return RationalInterval(exact(r));
    else return r.value;
  };
  const Seen& first = *window.front();
  const std::size_t n = window.size;
  const auto z = [&](const Seen* s) { return lift(s->x_leader) - lift(s->x); };
  Window<N> w;
  w.e = n > 1 ? lift(window[1]->time) - lift(first.time) : N(0);
  w.v0 = lift(first.v);
  w.v1 = n > 1 ? lift(window[1]->v) : w.v0;
  w.v2 = n > 2 ? lift(window[2]->v) : w.v1;
  w.z0 = first.followed ? z(&first) : N(0);
  w.z1 = n > 1 && window[1]->followed ? z(window[1]) : w.z0;
  w.vl0 = first.followed ? lift(first.v_leader) : N(0);
  w.vl1 = n > 1 && window[1]->followed ? lift(window[1]->v_leader) : w.vl0;
  w.steady = n > 1 && window[1]->v.text == first.v.text;
  return w;
}

struct Auditor::Impl {
  Params<FastInterval> p;  // used under UpwardRounding only
  Params<RationalInterval> exact_p;
  std::vector<PrincipleId> principles;
  AuditResult result;
  std::size_t step = 0;
  std::optional<Recorded> last_time;
  // Per vehicle and principle, the pair audit last used.
  struct Slot {
    std::string leader;
    PairAudit* audit = nullptr;
  };
  using Cache = std::array<Slot, 16>;
  // Per vehicle: its last two steps (newest first) and its pair audits.
  struct History {
    std::optional<Seen> last, before;
    Cache cache;
  };
  std::unordered_map<std::string, History> history;

  void check(PrincipleId id, const Span& window) {
    const Seen& first = *window.front();
    const int n = span(id);
    const bool led = needs_leader(id);
    if (led) {
      // The same leader throughout the window.
      for (int k = 0; k < n; ++k)
        if (!window[static_cast<std::size_t>(k)]->followed || window[static_cast<std::size_t>(k)]->leader != first.leader)
          return;
    }
    const auto fast = margins(id, p, window_of<FastInterval>(window));
    // The pair's audit: looked up once per vehicle, principle and leader.
    const std::string& leader = led || first.followed ? first.leader : empty;
    auto& slot = (*current_cache)[static_cast<std::size_t>(id)];
    if (!slot.audit || slot.leader != leader) slot = {leader, &result.pairs[id][{*current_vehicle, leader}]};
    PairAudit& audit = *slot.audit;
    ++audit.checked;
    // Intervals decide most steps; exact rationals the rest. The worst
    // margin is found among the steps whose intervals may be the lowest,
    // computed exactly at the end; the first violation exactly at once.
    bool violated = false, undecided = false;
    FastInterval lowest(HUGE_VAL);
    for (const auto& m : fast) {
      if (certainly_not(m.premise) || m.margin.inf() >= 0) continue;
      if (certainly(m.premise) && m.margin.sup() < 0) violated = true;
      else undecided = true;
      if (m.margin.inf() < lowest.inf()) lowest = m.margin;
    }
    if (!violated && !undecided) return;
    if (!violated) {
      // The intervals could not tell: exactly, it may hold.
      if (!exact_margin(id, window)) return;
    }
    ++audit.violations;
    if (!audit.first) audit.first = AuditViolation{first.time.text, *exact_margin(id, window)};
    auto& list = candidates[{id, {*current_vehicle, leader}}];
    double ceiling = HUGE_VAL;  // the lowest sup among the candidates
    for (const auto& c : list) {
      ceiling = std::min(ceiling, c.margin.sup());
      // The same numbers as an earlier candidate: the same margin, and the
      // earliest step is the one reported.
      if (same_numbers(c.window, window)) return;
    }
    if (lowest.inf() > ceiling) return;  // certainly not the worst
    std::vector<Seen> copy;
    for (std::size_t k = 0; k < window.size; ++k) copy.push_back(*window[k]);
    list.push_back({lowest, std::move(copy)});
    ceiling = std::min(ceiling, lowest.sup());
    list.erase(std::remove_if(list.begin(), list.end(), [&](const Candidate& c) { return c.margin.inf() > ceiling; }),
               list.end());
  }

  static bool same_numbers(const std::vector<Seen>& a, const Span& b) {
    if (a.size() != b.size) return false;
    for (std::size_t k = 0; k < a.size(); ++k) {
      const Seen& x = a[k];
      const Seen& y = *b[k];
      if (x.v.text != y.v.text || x.x.text != y.x.text || x.followed != y.followed) return false;
      if (x.followed && (x.x_leader.text != y.x_leader.text || x.v_leader.text != y.v_leader.text)) return false;
    }
    // The step e between the window's times counts too.
    if (a.size() > 1) {
      const Rational ea = exact(a[1].time) - exact(a[0].time), eb = exact(b[1]->time) - exact(b[0]->time);
      if (!(ea == eb)) return false;
    }
    return true;
  }

  // The exact margin of a window, if it violates (< 0, premises holding).
  std::optional<Rational> exact_margin(PrincipleId id, const Span& window) {
    ++result.exact_evaluations;
    std::optional<Rational> worst;
    for (const auto& m : margins(id, exact_p, window_of<RationalInterval>(window))) {
      if (!certainly(m.premise)) continue;
      const Rational q = m.margin.lower();  // a point: the data are exact decimals
      if (q < Rational(0) && (!worst || q < *worst)) worst = q;
    }
    return worst;
  }

  struct Candidate {
    FastInterval margin;
    std::vector<Seen> window;
  };
  std::map<std::pair<PrincipleId, std::pair<std::string, std::string>>, std::vector<Candidate>> candidates;

  void settle() {
    for (auto& [key, list] : candidates) {
      PairAudit& audit = result.pairs[key.first][key.second];
      for (const Candidate& c : list) {
        Span ptrs;
        for (const auto& x : c.window) ptrs.at[ptrs.size++] = &x;
        const auto m = exact_margin(key.first, ptrs);
        if (m && (!audit.worst || *m < audit.worst->margin)) audit.worst = AuditViolation{c.window.front().time.text, *m};
      }
    }
    candidates.clear();
  }

  const std::string* current_vehicle = nullptr;
  Cache* current_cache = nullptr;
  const std::string empty;
};

Auditor::Auditor(const ParameterSet& parameters, std::vector<PrincipleId> principles) : impl_(new Impl) {
  impl_->p = lift_params<FastInterval>(parameters);
  impl_->exact_p = lift_params<RationalInterval>(parameters);
  impl_->principles = principles.empty() ? audited_principles() : std::move(principles);
}

Auditor::~Auditor() { delete impl_; }

void Auditor::step(const std::string& time, const std::vector<ObservedVehicle>& vehicles) {
  Impl& m = *impl_;
  const Recorded t = record(time);
  if (m.last_time && !(exact(*m.last_time) < exact(t)))
    throw std::invalid_argument("time " + time + " s is not after the previous step's " + m.last_time->text + " s");
  std::unordered_map<std::string, std::size_t> index;
  index.reserve(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i)
    if (!index.emplace(vehicles[i].id, i).second)
      throw std::invalid_argument("vehicle " + vehicles[i].id + " twice at t = " + time + " s");
  std::vector<Seen> now(vehicles.size());
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    const ObservedVehicle& o = vehicles[i];
    Seen& s = now[i];
    s.step = m.step;
    s.time = t;
    s.v = record(o.speed);
    s.x = record(o.position);
    s.leader = o.leader;
    const auto it = o.leader.empty() ? index.end() : index.find(o.leader);
    if (!o.leader.empty() && (it == index.end() || o.leader == o.id))
      throw std::invalid_argument("vehicle " + o.id + "'s leader " + o.leader +
                                  (o.leader == o.id ? " is itself" : " is not recorded at t = " + time + " s"));
    if (it != index.end()) {
      s.followed = true;
      s.x_leader = record(vehicles[it->second].position);
      s.v_leader = record(vehicles[it->second].speed);
    }
  }
  ++m.result.steps;
  m.result.vehicle_steps += vehicles.size();
  const UpwardRounding upward;  // for the FastInterval screens of this step
  for (std::size_t i = 0; i < vehicles.size(); ++i) {
    Seen& s = now[i];
    if (s.followed) ++m.result.followed_steps;
    auto& h = m.history[vehicles[i].id];
    // Windows ending at this step: [this] for state principles, [prev,
    // this] and [prev2, prev, this] when those steps are consecutive.
    const Seen* prev = h.last && h.last->step + 1 == m.step ? &*h.last : nullptr;
    const Seen* prev2 = prev && h.before && h.before->step + 2 == m.step ? &*h.before : nullptr;
    m.current_vehicle = &vehicles[i].id;
    m.current_cache = &h.cache;
    for (const PrincipleId id : m.principles) {
      const int n = span(id);
      if (n == 1) m.check(id, Span{{&s, nullptr, nullptr}, 1});
      else if (n == 2 && prev) m.check(id, Span{{prev, &s, nullptr}, 2});
      else if (n == 3 && prev2) m.check(id, Span{{prev2, prev, &s}, 3});
    }
    h.before = std::move(h.last);
    h.last = std::move(s);
  }
  m.last_time = t;
  ++m.step;
}

AuditResult Auditor::finish() {
  impl_->settle();
  return std::move(impl_->result);
}

}  // namespace cfcert
