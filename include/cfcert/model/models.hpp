#pragma once
// The model catalogue and one entry point that evaluates any model on any
// number type. Models know nothing of verification: they map a state to
// the planned speed v(t+e); positions follow the symplectic scheme
//   X(t+e) = X(t) + e v(t+e),  z(t+e) = z(t) + e (v_L(t+e) - v(t+e)).
#include <string_view>
#include <vector>

#include "cfcert/model/gipps.hpp"
#include "cfcert/model/idm.hpp"
#include "cfcert/model/krauss.hpp"
#include "cfcert/model/newell.hpp"
#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"

namespace cfcert {

enum class ModelId { newell, ba_newell, bda_newell, idm, idm_2013, gipps_simplified, gipps, krauss };

struct ModelInfo {
  ModelId id;
  const char* name;       // the spec's "model" value
  const char* title;
  const char* equation;   // where the paper states it
  std::vector<ParameterId> parameters;  // those the update reads
  std::vector<Phase> phases;            // the branches it can report
  bool has_disturbance;   // reads the dawdling input eta in [0, 1]
};

const std::vector<ModelInfo>& model_table();
const ModelInfo& model_info(ModelId id);
const ModelInfo* find_model(std::string_view name);

// Other inputs of a transition: the step e (s) and the Krauss dawdling eta.
template <class N> Update<N> evaluate(ModelId model, const Params<N>& p, const State<N>& s,
                                      const N& e, const N& dawdle) {
  switch (model) {
    case ModelId::newell: return models::newell(p, s, e);
    case ModelId::ba_newell: return models::ba_newell(p, s, e);
    case ModelId::bda_newell: return models::bda_newell(p, s, e);
    case ModelId::idm: return models::idm(p, s, e);
    case ModelId::idm_2013: return models::idm_2013(p, s, e);
    case ModelId::gipps_simplified: return models::gipps_simplified(p, s, e);
    case ModelId::gipps: return models::gipps(p, s, e);
    case ModelId::krauss: return models::krauss(p, s, e, dawdle);
  }
  return Update<N>{};
}

}  // namespace cfcert
