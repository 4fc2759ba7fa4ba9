#pragma once
// The certificate checker (docs/certificate.md): re-validates what a
// certificate claims without the search engines. Its trust base is the
// statement of the questions (the model and principle templates, the
// symbolic form they are built in, statement/question.hpp) and exact rational
// interval arithmetic; not the branch and bound, its heuristics, its
// double-precision tiers or its bookkeeping.
//
// A cover is checked by walking its split tree from the domain: every
// split must cut a free variable strictly inside its range, the leaves
// must come out exactly when the tree closes, and every leaf must be
// decided again, in exact rational intervals (square roots enclosed to
// 128 bits), by the method it names.
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "cfcert/statement/question.hpp"

namespace cfcert::check {

// One question's proof: a cover per obligation, by name, in the
// question's own order.
struct QuestionProof {
  std::string role;  // "one_step", or invariant_questions()'s roles
  std::vector<std::pair<std::string, Cover>> obligations;
};

// A grid invariant's proof (engine/grid.hpp): the region, the coarsest
// grid and the partition's tree (GridResult::tree), and for "trace into a
// grid invariant" the trace before it.
struct GridProof {
  Range v, z;
  Rational origin_v, origin_z, width_v, width_z;
  unsigned cells_v = 0, cells_z = 0;
  std::string tree;
  // Without a leader dimension: the leader's speeds at every step, when
  // narrower than its class's range (m/s).
  std::optional<Range> leader;
  // The leader's speed as the third dimension: its region, and the
  // coarsest grid's origin, width and cells along it (m/s).
  struct LeaderAxis {
    Range region;
    Rational origin, width;
    unsigned cells = 0;
  };
  std::optional<LeaderAxis> leader_axis;
  std::optional<LeadIn> lead_in;
  // "traces into a grid invariant": tubes from consecutive segments of the
  // equilibrium line that together are the initial set (LeadIn::v0_to).
  std::vector<LeadIn> lead_ins;
};

// What a certificate claims of one principle: it holds one step ahead on
// the problem's domain (one_step), and/or for all time from an initial set,
// by an invariant (all_time): a one-step inductive one (premises,
// templates, questions) or a grid one (grid).
struct PrincipleClaim {
  CertifyProblem problem;
  std::optional<QuestionProof> one_step;
  struct AllTime {
    InitialSet initial;
    std::vector<PrincipleId> premises;  // the invariant's
    std::vector<Template> templates;
    unsigned reached_after = 0;            // 1: I holds the initial set's image after one step
    Unbounded relaxed;                     // ends of v and z where I reaches to infinity
    std::optional<Core> core;              // I = T u O: O, an energy level set round the stop
    std::vector<QuestionProof> questions;  // in invariant_questions() order
    std::optional<GridProof> grid;         // instead of the three above
    // Instead of a proof: well-definedness, the update defined at every
    // state (problem::defined_everywhere, decided again by the checker).
    bool defined_everywhere = false;
  };
  std::optional<AllTime> all_time;
};

struct CheckOutcome {
  bool valid = false;
  std::string failure;  // the first failing obligation: where, and why
  std::uint64_t leaves = 0, splits = 0;
};

// Re-validates one obligation's cover.
CheckOutcome check_cover(const CertifyProblem& problem, const std::string& obligation, const Cover& cover);

// Re-validates a question's proof: every obligation of the problem is
// present, in order, and its cover checks.
CheckOutcome check_question(const CertifyProblem& problem, const QuestionProof& proof);

// Re-validates a principle's claims; the for-all-time questions are
// rebuilt from the claim (invariant_questions), not read from the
// certificate, and the initial set must lie in the domain.
CheckOutcome check_claim(const PrincipleClaim& claim);

// Re-validates a grid invariant W for all time from the initial set, in
// outward-rounded intervals of doubles (thousands of steps per cell are
// out of reach of exact arithmetic): the tree is well formed and covers
// the region with cells that are exact doubles; from each cell of W, each
// of its K steps keeps the principle's state form, the model defined and
// every obligation, and the K-th step's enclosure lies in the region and
// meets only cells of W; the initial set (or the lead-in trace's last
// state, after every one of its steps is proved again) lies in W.
CheckOutcome check_grid(const CertifyProblem& problem, const InitialSet& initial, const GridProof& proof);

// What a diagram certificate claims: for every spacing z in the range
// there is exactly one steady speed V(z) in [0, mu] at step e.
struct DiagramClaim {
  ModelId model = ModelId::newell;
  ParameterSet parameters;
  Rational e{0};
  Range z{Rational(0), Rational(0)};
  DiagramCover cover;
};

// Re-validates it: g(v, z) = F(v, z, v_L = v) - v is defined on the whole
// box, g(0, z) >= 0 and g(mu, z) <= 0 on every piece of the two edge covers
// (a steady speed exists), and on every piece of the (v, z) cover g != 0
// or dg/dv < 0 where g's zeros are decided (it is unique).
CheckOutcome check_diagram(const DiagramClaim& claim);

}  // namespace cfcert::check
