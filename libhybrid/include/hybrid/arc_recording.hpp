#pragma once
// What an arc keeps of the samples pushed into it (HybridArc::set_recording;
// SimulationOptions::recording, MoreauOptions::recording).
#include <functional>
#include <span>

namespace hybrid {

// `every_sample`: all of them. `flow_interval_ends`: the first and the latest
// sample of each flow interval (so both samples of every jump), for a caller
// that reports only the end of a solution (final state, jump times, counts):
// memory grows with the jumps, not with the horizon.
enum class ArcRecording { every_sample, flow_interval_ends };

// With flow_interval_ends, a sample where the watch changes value from the
// previous sample is kept too, with that previous one. E.g. "the distance to
// the attractor is above a threshold": the settling time on the kept
// samples is the full arc's.
using ArcWatch = std::function<bool(std::span<const double>)>;

}  // namespace hybrid
