// Once per render: which effects the scene calls for, and why (the --stats
// "effects" report). Per-footprint decisions happen in the kernel.
#pragma once
#include <vector>

#include "grooves/effects.h"
#include "grooves/groove_data.h"

namespace furrow {

EffectPlan planEffects(const std::vector<GrooveSurface>& surfaces, size_t lightCount,
                       const GrooveSettings& settings);

}  // namespace furrow
