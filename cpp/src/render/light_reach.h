// Effect selection (issue 9): which lights can light a grooved surface from
// above at all. A light below every grooved triangle's plane (a distant
// light) or behind every one (a point light) casts no groove shadow, so
// shadowing is reported off for it rather than counted as "enabled" while
// doing no work. Area and dome lights, and grooved meshes placed by
// instancing, are counted as reaching (conservatively).
#pragma once
#include <cstddef>

#include "scene/scene.h"

namespace furrow {

size_t lightsReachingGroovedSurfaces(const Scene& scene);

}  // namespace furrow
