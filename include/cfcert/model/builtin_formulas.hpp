#pragma once
// Each built-in model written as a custom model (docs/custom-models.md):
// `cfcert models --formula NAME` prints it, specs/models/ holds the same
// files, and tests/formula_models_test.py checks they give the built-in's
// figures and verdicts.
#include <utility>

#include "cfcert/model/model_info.hpp"

namespace cfcert {

// The model's definition as JSON text; nullptr for ModelId::custom.
const char* builtin_formula(ModelId id);

}  // namespace cfcert
