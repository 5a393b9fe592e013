// UsdLux lights after the Python light adapter has resolved intensity,
// exposure, color, colorTemperature and normalize into radiance
// (docs/conventions.md); one file per light type in lights/, each with a
// sampleLi(query, u1, u2, sample) as in pbrt-v4.
#pragma once
#include "scene/lights/cylinder_light.h"
#include "scene/lights/disk_light.h"
#include "scene/lights/distant_light.h"
#include "scene/lights/dome_light.h"
#include "scene/lights/light_sample.h"
#include "scene/lights/point_light.h"
#include "scene/lights/rect_light.h"
#include "scene/lights/sphere_light.h"
