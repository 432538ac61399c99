#pragma once
// Several x0: hybrid::parallel_for (libhybrid/parallel_for.hpp, the one
// scheduler, shared with hybrid::simulate_moreau_ensemble) with the
// command line's check of --threads.
#include <cstddef>
#include <functional>
#include <vector>

#include "hybrid/parallel_for.hpp"

namespace hybridsim {

using hybrid::ParallelHooks;

// 0 → std::thread::hardware_concurrency() (1 if unknown), capped at n;
// throws hybrid::InvalidArgument naming --threads for a negative count.
int worker_threads(int requested, std::size_t n);

// Returns, per index, whether run(i) was started (all true unless stopped).
std::vector<bool> run_in_parallel(std::size_t n, int threads, const std::function<void(std::size_t)>& run,
                                  const ParallelHooks& hooks = {});

}  // namespace hybridsim
