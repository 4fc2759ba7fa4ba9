// Linked with the checker library alone (cfcert_checker: the statement
// layer, numbers, models and principles): if the checker ever calls search
// code (engine/), this does not link and the build fails. Run by ctest, it
// also checks Lemma 3.1's one-leaf proof and rejects a proof with no leaf.
#include <cstdio>

#include "cfcert/check/checker.hpp"

using namespace cfcert;

int main() {
  CertifyProblem p;
  p.model = ModelId::newell;
  p.principle = PrincipleId::comfort_jam_spacing;
  p.premises = {PrincipleId::comfort_jam_spacing, PrincipleId::forward_travel};
  p.leader.kind = LeaderClass::bounded;
  p.leader.max_speed = Rational(30);
  const Range speeds{Rational(0), Rational(30)};
  for (auto& r : p.domain) r = speeds;
  p.domain[static_cast<int>(Var::z)] = {Rational(0), Rational(650)};
  p.domain[static_cast<int>(Var::e)] = {Rational(0), Rational(8, 5)};
  p.domain[static_cast<int>(Var::dawdle)] = p.domain[static_cast<int>(Var::dawdle2)] = {Rational(0), Rational(1)};
  check::QuestionProof proof{"one_step", {{"spacing", Cover{CoverNode{CoverNode::gradient, -1, Rational(0)}}}}};
  const check::CheckOutcome good = check::check_question(p, proof);
  proof.obligations[0].second.clear();
  const check::CheckOutcome empty = check::check_question(p, proof);
  std::printf("Lemma 3.1, one leaf: %s; no leaf: %s\n", good.valid ? "valid" : good.failure.c_str(),
              empty.valid ? "valid" : "rejected");
  const int failed = (good.valid ? 0 : 1) + (empty.valid ? 1 : 0);
  std::printf("%d passed, %d failed\n", 2 - failed, failed);
  return failed == 0 ? 0 : 1;
}
