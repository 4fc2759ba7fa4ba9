#pragma once
// The model catalogue and one entry point that evaluates any model on any
// number type. Models know nothing of verification: they map a state to
// the planned speed v(t+e); positions follow the symplectic scheme
//   X(t+e) = X(t) + e v(t+e),  z(t+e) = z(t) + e (v_L(t+e) - v(t+e)).
#include <string_view>
#include <vector>

#include "cfcert/model/custom.hpp"
#include "cfcert/model/gipps.hpp"
#include "cfcert/model/idm.hpp"
#include "cfcert/model/krauss.hpp"
#include "cfcert/model/newell.hpp"
#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"

namespace cfcert {

// The built-in models (model_table) and custom ones (ModelId::custom, their
// formula in the parameter set).
const std::vector<ModelInfo>& model_table();
// A built-in model's row; for ModelId::custom, throws std::logic_error:
// its row is the parameter set's (the overload below).
const ModelInfo& model_info(ModelId id);
// The model's row: a built-in's, or the custom model's of `parameters`.
const ModelInfo& model_info(ModelId id, const ParameterSet& parameters);
const ModelInfo* find_model(std::string_view name);
// A phase's name: a built-in Phase's, or the custom model's branch.
std::string phase_name(unsigned bit, const ParameterSet& parameters);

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
    case ModelId::custom: return custom_update(p, s, e, dawdle);
  }
  return Update<N>{};
}

}  // namespace cfcert
