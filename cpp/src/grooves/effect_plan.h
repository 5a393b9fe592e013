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

// Section 6: indirect (specular chains) where some grooved surface has a
// mirror facet or some plain mesh a mirror material and the bounce budget
// is > 0; transmission where a material has opacity < 1 without a cut-out
// threshold; glossy_indirect (6.3) where some surface is glossy (opaque,
// 0 < roughness), groove:glossyDirections > 0 and the budget is > 0.
// Counts from the scene (render/integrator.cpp).
struct SpecularCounts {
  size_t mirrorGrooveSurfaces = 0;  // grooved surfaces with a mirror facet or ground
  size_t mirrorMeshes = 0;          // other meshes with a mirror material
  size_t transmissiveMaterials = 0;
  size_t glossySurfaces = 0;        // grooved surfaces and meshes with a glossy material
};
void planIndirect(EffectPlan& plan, const GrooveSettings& settings, const SpecularCounts& counts);

}  // namespace furrow
