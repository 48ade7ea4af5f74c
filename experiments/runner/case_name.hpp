// Experiment case names ↔ steering-law options.
//
// Naming rule: law[-index][-exact|-paper][-th<Th>][-floor][-rl<rate>][-<backend>], e.g.
//   pinv, lee-V3, lee-V2-th0.1, lee-V1-exact, lee-V3-floor, lee-V1-ceres, sr, gsr, sda, lg
// `lee` defaults to the paper's Hessian mode (as the paper ran it); -exact selects the true one.
// Parameters not in the name (c, ρ, λ0, …) come from the defaults passed in.
#pragma once

#include <string>

#include "cmglab/steering/law.hpp"

namespace cmglab {

// Throws std::invalid_argument naming the case and the token it did not understand.
LawOptions ParseCaseName(const std::string& name, const LawOptions& defaults);

}  // namespace cmglab
