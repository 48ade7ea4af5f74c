// Experiment case names ↔ steering-law options.
//
// Naming rule: law[-index][-exact|-paper][-th<Th>][-floor][-rl<rate>][-<backend>], e.g.
//   pinv, lee-V3, lee-V2-th0.1, lee-V1-exact, lee-V3-floor, lee-V1-ceres, sr, gsr, sda, lg
// Eq. (8) by a solver back-end: lee[-index][-full|-model][-bounded][-tw<w>]-<backend>, e.g.
// lee-V3-bounded-ipopt (the rate limit as box constraints), lee-V3-model-bounded-tw1e4-ceres (the
// torque as a penalty of weight 1e4: a bounded least-squares problem Ceres solves).
// The receding-horizon law: mpc[-index]-k<K>-<preview|hold>-<backend>, e.g. mpc-k20-preview-ipopt,
// mpc-V3-k20-hold-ipopt (K → parameter mpc.K, preview/hold → mpc.preview).
// `lee` defaults to the paper's Hessian mode (as the paper ran it); -exact selects the true one.
// Parameters not in the name (c, ρ, λ0, …) come from the defaults passed in. Laws, indices and
// back-ends are looked up in their registries (SteeringLawNames, IndexNames, the back-ends of
// solvers/ and KnownSteeringBackendNames): a registered one is valid here without an edit.
#pragma once

#include <string>
#include <vector>

#include "cmglab/steering/law.hpp"

namespace cmglab {

// Throws std::invalid_argument naming the case and the token it did not understand.
LawOptions ParseCaseName(const std::string& name, const LawOptions& defaults);

// The back-end names of a case name's last token: those registered with the core and every
// adapter solvers/ has (compiled or not, so that a case of a back-end left out of the build can
// be skipped with a note). "analytic" first.
std::vector<std::string> BackendTokens();

// The naming rule with the registered names, for help texts and error messages.
std::string CaseNameRule();

}  // namespace cmglab
