#pragma once
// `cpwalk bench --worst`: worst-case cycle time over a long stress loop (issue 6 §3).

#include <cstdint>

namespace cpwalk::cli {

/// Runs `cycles` control cycles of the stress loop (analysis/stress_loop.hpp) with the default
/// settings and the QP iteration cap in force (`max_iterations`, 0: the default), and prints the
/// cycle-time percentiles (all cycles, and the 3 cycles right after each push), the largest QP
/// iteration counts, how often the cap or a fallback acted, and whether the maximum stays below
/// `budget_us`. With `repeats` > 1 the (deterministic) loop runs that many times and each cycle
/// counts with its shortest time. Returns 0 (1 if a repeat did not reproduce the first run).
int run_bench_worst(long cycles, std::uint64_t seed, double budget_us, int max_iterations,
                    bool json, int repeats = 1);

}  // namespace cpwalk::cli
