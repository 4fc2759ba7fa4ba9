#include "cfcert/engine/region.hpp"

#include <algorithm>
#include <chrono>
#include <deque>
#include <stdexcept>

namespace cfcert {

CertifyProblem with_parameter_box(const CertifyProblem& base, const std::vector<Range>& box) {
  if (box.size() != base.ranged.size()) throw std::invalid_argument("a parameter box per ranging parameter");
  CertifyProblem p = base;
  for (std::size_t k = 0; k < box.size(); ++k) p.domain[static_cast<std::size_t>(first_parameter_var) + k] = box[k];
  if (p.gap_from) {
    const auto it = std::find(p.ranged.begin(), p.ranged.end(), *p.gap_from);
    if (it != p.ranged.end()) {
      const Range& jam = box[static_cast<std::size_t>(it - p.ranged.begin())];
      Range& z = p.domain[static_cast<int>(Var::z)];
      const Rational lo = p.z_range.lo - jam.hi;
      z = {lo < Rational(0) ? Rational(0) : lo, p.z_range.hi - jam.lo};  // gap >= 0: the premise
      if (z.hi < z.lo) z.hi = z.lo;
    }
  }
  return p;
}

namespace {

// Stage 1: the verdict over one region: one step ahead, or for all time.
Region decide(const CertifyProblem& base, const std::vector<Range>& box, const RegionOptions& o,
              const AllTimeRegions* all_time) {
  CertifyBudget budget;
  budget.max_boxes = o.boxes_per_region;
  budget.time_limit = 0;  // the box budget alone: the same verdict on any machine
  budget.threads = o.threads;
  budget.progress = o.progress;
  const CertifyProblem problem = with_parameter_box(base, box);
  Region out;
  out.box = box;
  if (all_time) {
    AllTimeOptions options = all_time->options;
    options.invariant_seconds = 0;  // step and box budgets only
    options.invariant_boxes = o.boxes_per_region;
    options.exact_seconds = 1e9;
    options.progress = o.progress;
    const AllTimeResult r = certify_all_time(problem, all_time->initial, all_time->leader, options, budget);
    out.verdict = r.verdict;
    out.boxes = r.boxes;
    out.traces = r.traces;
    if (r.violation) {
      for (const auto& [id, value] : r.violation->parameter_point) out.witness_point.push_back(value);
      out.trace = r.violation;
    }
    if (r.verdict == Verdict::inconclusive) {
      for (const std::string& note : r.notes) out.reason += (out.reason.empty() ? "" : "; ") + note;
      if (out.reason.empty()) out.reason = "undecided";
    }
    return out;
  }
  const CertifyResult r = certify(problem, budget);
  out.verdict = r.verdict;
  out.boxes = r.stats.boxes;
  if (r.counterexample) {
    out.witness = r.counterexample;
    for (std::size_t k = 0; k < box.size(); ++k)
      out.witness_point.push_back(r.counterexample->point[static_cast<std::size_t>(first_parameter_var) + k]);
  }
  if (r.verdict == Verdict::inconclusive)
    out.reason = r.unresolved.empty() ? "one-step budget spent" : r.unresolved.front().reason;
  return out;
}

// Stage 2: where to halve an undecided region, if anywhere: the side
// widest against its resolution, when wider than it.
std::optional<std::size_t> split_side(const std::vector<Range>& box, const std::vector<Rational>& resolution) {
  std::optional<std::size_t> best;
  Rational best_ratio(0);
  for (std::size_t k = 0; k < box.size(); ++k) {
    const Rational ratio = (box[k].hi - box[k].lo) / resolution[k];
    if (Rational(1) < ratio && (!best || best_ratio < ratio)) best = k, best_ratio = ratio;
  }
  return best;
}

bool lower_corner_before(const Region& a, const Region& b) {
  for (std::size_t k = 0; k < a.box.size(); ++k) {
    if (a.box[k].lo < b.box[k].lo) return true;
    if (b.box[k].lo < a.box[k].lo) return false;
  }
  return false;
}

// Stage 3, one parameter: where the verdict changes between decided
// regions (inconclusive ones between them widen the interval).
std::vector<VerdictChange> transitions_of(const std::vector<Region>& regions, std::size_t ranged_index) {
  std::vector<VerdictChange> out;
  const Region* last = nullptr;
  const auto known_hi = [&](const Region& r) {
    return r.verdict == Verdict::violated ? r.witness_point[ranged_index] : r.box[ranged_index].hi;
  };
  const auto known_lo = [&](const Region& r) {
    return r.verdict == Verdict::violated ? r.witness_point[ranged_index] : r.box[ranged_index].lo;
  };
  for (const Region& r : regions) {
    if (r.verdict == Verdict::inconclusive) continue;
    if (last && last->verdict != r.verdict) out.push_back({last->verdict, r.verdict, {known_hi(*last), known_lo(r)}});
    last = &r;
  }
  return out;
}

}  // namespace

RegionResult pave(const CertifyProblem& base, const RegionOptions& o, const AllTimeRegions* all_time) {
  if (base.ranged.empty()) throw std::invalid_argument("no parameter ranges");
  if (o.resolution.size() != base.ranged.size()) throw std::invalid_argument("a resolution per ranging parameter");
  for (const Rational& r : o.resolution)
    if (!(Rational(0) < r)) throw std::invalid_argument("resolutions must be > 0");
  const auto start = std::chrono::steady_clock::now();
  const auto elapsed = [&] { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(); };
  RegionResult out;
  std::vector<Range> full;
  for (std::size_t k = 0; k < base.ranged.size(); ++k) full.push_back(base.domain[static_cast<std::size_t>(first_parameter_var) + k]);
  // A region carries the witness of the violated region it was cut from,
  // when the witness lies in it: it is violated without another search.
  struct Pending {
    std::vector<Range> box;
    std::optional<Region> witness;  // the violated region cut, its witness in this box
  };
  const auto contains = [&](const std::vector<Range>& box, const std::vector<Rational>& w) {
    for (std::size_t k = 0; k < box.size(); ++k)
      if (w[k] < box[k].lo || box[k].hi < w[k]) return false;
    return true;
  };
  std::deque<Pending> queue;
  queue.push_back({full, std::nullopt});
  while (!queue.empty()) {
    Pending item = std::move(queue.front());
    queue.pop_front();
    Region r;
    if (item.witness) {
      r = std::move(*item.witness);
      r.box = item.box;
      r.boxes = 0, r.traces = 0;
    } else if (out.certified_runs >= o.max_regions || (o.time_limit > 0 && elapsed() > o.time_limit)) {
      out.budget_spent = true;
      r.box = std::move(item.box);
      r.reason = "region budget spent";
      out.regions.push_back(std::move(r));
      continue;
    } else {
      r = decide(base, item.box, o, all_time);
      ++out.certified_runs;
    }
    const auto side = r.verdict == Verdict::certified ? std::nullopt : split_side(r.box, o.resolution);
    if (!side) {
      if (o.progress) {  // display only
        double share = 1;
        for (std::size_t k = 0; k < r.box.size(); ++k)
          share *= to_nearest_double((r.box[k].hi - r.box[k].lo) / (full[k].hi - full[k].lo));
        const auto ppm = static_cast<std::uint64_t>(share * 1e6 + 0.5);
        count_progress(&ProgressCounters::regions, o.progress, 1);
        if (r.verdict == Verdict::certified) count_progress(&ProgressCounters::certified_ppm, o.progress, ppm);
        if (r.verdict == Verdict::violated) count_progress(&ProgressCounters::violated_ppm, o.progress, ppm);
      }
      out.regions.push_back(std::move(r));
      continue;
    }
    const Rational cut = short_rational_near_middle(r.box[*side].lo, r.box[*side].hi);
    Pending first{r.box, std::nullopt}, second{r.box, std::nullopt};
    first.box[*side].hi = cut;
    second.box[*side].lo = cut;
    if (r.verdict == Verdict::violated && r.witness_point.size() == r.box.size())
      (contains(first.box, r.witness_point) ? first : second).witness = r;
    queue.push_back(std::move(first));
    queue.push_back(std::move(second));
  }
  std::sort(out.regions.begin(), out.regions.end(), lower_corner_before);
  if (base.ranged.size() == 1) out.transitions = transitions_of(out.regions, 0);
  out.seconds = elapsed();
  return out;
}

}  // namespace cfcert
