#pragma once
// A model's row in the catalogue: its name, what it reads, the phases it
// reports. Built-in models have static rows; a custom model (a formula in
// the spec) carries its own.
#include <vector>

#include "cfcert/model/parameters.hpp"
#include "cfcert/model/update.hpp"

namespace cfcert {

enum class ModelId { newell, ba_newell, bda_newell, idm, idm_2013, gipps_simplified, gipps, krauss, custom };

struct ModelInfo {
  ModelId id;
  const char* name;       // the spec's "model" value
  const char* title;
  const char* equation;   // where the paper states it (a custom model: its update)
  std::vector<ParameterId> parameters;  // those the update reads
  std::vector<Phase> phases;            // the branches it can report
  bool has_disturbance;   // reads the dawdling input eta in [0, 1]
};

}  // namespace cfcert
