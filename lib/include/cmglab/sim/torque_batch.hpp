// Batched torque generation: four independent runs of one law stepped together, one run per SIMD
// lane (docs/performance.md#batched-steering-across-runs).
//
// A Monte Carlo study runs the same law on many (start, torque profile) pairs. For the 4-CMG
// array, RunTorqueGenerationBatch4 advances four such runs in one loop whose state is laid out
// structure-of-arrays: every scalar of the scalar loop (an angle, an entry of F or FFᵀ, a
// statistic) becomes a GCC vector of four doubles, lane j holding run j. Each lane performs the
// IEEE operations of RunTorqueGeneration (torque_simulation.hpp) in the same order, so every
// statistic is the same bits as the scalar run's; where the scalar law branches off its common
// path (a rejected Cholesky factorisation, the pseudo-inverse fallback, a nearly repeated
// eigenvalue pair of FFᵀ), that lane is computed by the scalar code itself for that step. A lane
// that meets what the scalar loop would throw for (a non-finite or out-of-range angle, a non-finite
// command) ends the batch: it returns false and the caller runs the four runs one by one.
//
// The kernel is compiled for baseline x86-64 and for AVX2 and chosen at run time for the CPU, as
// SinCos4 is (no FMA in either, so both give the same bits).
//
//   if (HasTorqueBatchKernel(options, run)) {
//     TorqueRunStats stats[4];
//     if (RunTorqueGenerationBatch4(options, model, starts, profiles, run, stats)) ...
//   }
#pragma once

#include <string>

#include "cmglab/sim/torque_simulation.hpp"

namespace cmglab {

inline constexpr int kTorqueBatchLanes = 4;

// Whether a batched kernel steps this law with these options (else false, the reason in *why).
// Today: pinv, sr, sda, lg, and lee with V3 or V5 (any limiter threshold) or with V1, V2, V4 or
// V6 in the paper's Hessian mode (any threshold), W = I and no eigenvalue floor; the analytic back-end, no
// rate limit, no recording, no reported index and no encounter classification (the Monte Carlo's
// settings). The four profiles must be sinusoids of one shape (RunTorqueGenerationBatch4).
bool HasTorqueBatchKernel(const LawOptions& law, const TorqueRunOptions& run,
                          std::string* why = nullptr);

// The four runs gamma0[j], torque[j] (j = 0…3) of the law; stats[j] gets every field of
// RunTorqueGeneration's TorqueRunStats for that run (same bits; `seconds` is the batch's wall time
// for every lane). Returns false, with stats untouched, if the batch cannot be run as the scalar
// runs would be (see above), or if the four profiles are not three channels of sinusoids (and
// constants) of one shape; throws std::invalid_argument if HasTorqueBatchKernel is false.
bool RunTorqueGenerationBatch4(const LawOptions& law, const ArrayModel<4>& model,
                               const VecN<4>* gamma0, const TorqueProfile* const* torque,
                               const TorqueRunOptions& run, TorqueRunStats* stats);

namespace torque_batch_detail {
bool HasAvx2();  // RunTorqueGenerationBatch4 runs the AVX2 variant (else the baseline one)
// RunTorqueGenerationBatch4 on the variant named (avx2 only where HasAvx2()), for tests.
bool RunVariant(bool avx2, const LawOptions& law, const ArrayModel<4>& model, const VecN<4>* gamma0,
                const TorqueProfile* const* torque, const TorqueRunOptions& run,
                TorqueRunStats* stats);
}  // namespace torque_batch_detail

}  // namespace cmglab
