// The process-wide lock around every call into Ipopt (why: ipopt_backend.cpp). Shared by the
// eq. (8) adapter and the formulation adapter, so that their solves never overlap.
#pragma once

#include <mutex>

namespace cmglab::solvers {

extern std::mutex g_ipopt_mutex;  // defined in ipopt_backend.cpp

}  // namespace cmglab::solvers
