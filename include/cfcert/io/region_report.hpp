#pragma once
// What `cfcert region` writes (docs/regions.md): the paving of each
// principle's parameter box as JSON (specs/region-report.schema.json), as
// CSV (a row per region), and as an SVG map: a bar along the parameter for
// one ranging parameter (the transitions marked), the parameter plane for
// two (or the first two, the others' ranges named in the title).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cfcert/engine/region.hpp"
#include "cfcert/io/spec.hpp"

namespace cfcert {

struct PrincipleRegions {
  CertifyProblem problem;
  RegionOptions options;
  RegionResult result;
};

// The verdict of a paving: certified when every region is, violated when
// one is, else inconclusive.
Verdict paving_verdict(const RegionResult& r);

nlohmann::json region_report(const Spec& spec, const std::vector<PrincipleRegions>& principles);
std::string region_csv(const std::vector<PrincipleRegions>& principles);
std::string region_svg(const std::vector<PrincipleRegions>& principles);

}  // namespace cfcert
