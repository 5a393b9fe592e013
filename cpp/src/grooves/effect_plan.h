// Once per render: which effects the scene calls for, and why (the --stats
// "effects" report). Per-footprint decisions happen in the kernel.
#pragma once
#include <vector>

#include "grooves/effects.h"
#include "grooves/groove_data.h"

namespace furrow {

// lightsReaching: how many of the lights can light some grooved surface
// from above (render/light_reach.h); shadowing needs one.
EffectPlan planEffects(const std::vector<GrooveSurface>& surfaces, size_t lightCount,
                       const GrooveSettings& settings, size_t lightsReaching);
inline EffectPlan planEffects(const std::vector<GrooveSurface>& surfaces, size_t lightCount,
                              const GrooveSettings& settings) {
  return planEffects(surfaces, lightCount, settings, lightCount);
}

}  // namespace furrow
