// TomlContract (contracts.hpp): the experiment TOML reader (experiments/runner/config.cpp) and the
// validation of every experiment kind, as `cmglab run` loads a file, stopped before computing.
#include "contracts.hpp"
#include "experiment.hpp"
#include "fuzz_check.hpp"

namespace cmglab::fuzz {

std::string TomlContract(const std::string& text, bool* valid) {
  return OneLineErrorNaming<ConfigError>([&] { ValidateExperimentText(text, "fuzz.toml"); },
                                         "fuzz.toml", "a ConfigError", valid);
}

}  // namespace cmglab::fuzz
