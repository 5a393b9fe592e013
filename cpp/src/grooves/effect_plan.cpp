#include "grooves/effect_plan.h"

#include <string>

namespace furrow {
namespace {

void decide(EffectPlan& plan, const GrooveSettings& st, Effect e, bool needed,
            const std::string& whyNeeded, const std::string& whyNot) {
  const size_t i = size_t(e);
  if (!needed) {
    plan.on[i] = false;
    plan.reason[i] = whyNot;
  } else if (!st.allowed[i]) {
    plan.on[i] = false;
    plan.reason[i] = whyNeeded + ", but switched off (--effects or GrooveRenderSettingsAPI)";
  } else {
    plan.on[i] = true;
    plan.reason[i] = whyNeeded;
  }
}

// "1 surface has", "2 surfaces have": one grammar for every reason.
std::string count(size_t n, const char* one, const char* many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}
std::string surfaces_have(size_t n, const char* what) {
  return count(n, "surface", "surfaces") + (n == 1 ? " has " : " have ") + what;
}

}  // namespace

EffectPlan planEffects(const std::vector<GrooveSurface>& surfaces, size_t lightCount,
                       const GrooveSettings& st, size_t lightsReaching) {
  size_t profiles = 0, relief = 0, peaks = 0, crossing = 0, ends = 0, curved = 0, paths = 0;
  for (const GrooveSurface& s : surfaces) {
    paths += s.pathCount();
    for (const GrooveProfileData& p : s.profiles) {
      ++profiles;
      relief += !p.flat();
      peaks += p.wMax > 0;
    }
    crossing += s.anyNonParallel;
    ends += s.anyEnds;
    curved += s.curved || s.varyingScale;
  }
  EffectPlan plan;
  const std::string nProfiles = std::to_string(relief) + " of " +
                                count(profiles, "profile", "profiles") +
                                (relief == 1 ? " has relief" : " have relief");
  decide(plan, st, Effect::Masking, relief > 0 && paths > 0, nProfiles,
         paths == 0 ? "no grooves in the scene" : "every profile is flat: nothing can be masked");
  decide(plan, st, Effect::Shadowing, relief > 0 && paths > 0 && lightsReaching > 0,
         nProfiles + " and the scene has " + count(lightCount, "light", "lights") +
             (lightsReaching < lightCount
                  ? " (" + std::to_string(lightsReaching) + " above a grooved surface)"
                  : ""),
         lightCount == 0 ? "the scene has no lights"
         : lightsReaching == 0
             ? "every light is below the grooved surfaces (as the camera sees them): no light "
               "can cast a groove shadow"
             : "no profile can cast a shadow");
  decide(plan, st, Effect::Peaks, peaks > 0,
         count(peaks, "profile", "profiles") + (peaks == 1 ? " protrudes" : " protrude") +
             " (w > 0): boxes grow by h tan(theta)",
         "no profile protrudes above the surface");
  decide(plan, st, Effect::Oversampling, curved > 0,
         surfaces_have(curved, "curved paths or varying scales"),
         "all paths are straight with constant scale");
  // Section 5: only where a surface has crossings (non-parallel pieces,
  // bends) or open paths; per footprint only where they are in its region.
  // How such a footprint is measured (furrow:section5Footprint) is part of
  // the reason: polygons, or the paper's two segments (5.6).
  const std::string measured =
      st.section5Footprint == Section5Footprint::Segments
          ? "by two segments weighted as Jones and Perry (section 5.6)"
          : "as polygons (section 5)";
  decide(plan, st, Effect::Intersections, crossing > 0,
         surfaces_have(crossing, "non-parallel grooves (crossings, bends)") +
             ": footprints holding them are evaluated " + measured,
         "all grooves of each surface are parallel");
  decide(plan, st, Effect::Ends, ends > 0,
         surfaces_have(ends, "paths with ends") +
             ": footprints holding an end are evaluated " + measured,
         "every path is a closed loop or ends on its surface's UV border (where it runs off "
         "the surface: no end)");
  planIndirect(plan, st, {});
  return plan;
}

void planIndirect(EffectPlan& plan, const GrooveSettings& st, const SpecularCounts& c) {
  const size_t specular = c.mirrorGrooveSurfaces + c.mirrorMeshes + c.transmissiveMaterials;
  std::string what;
  const auto add = [&](const std::string& part) { what += (what.empty() ? "" : " and ") + part; };
  if (c.mirrorGrooveSurfaces > 0)
    add(count(c.mirrorGrooveSurfaces, "grooved surface", "grooved surfaces") +
        (c.mirrorGrooveSurfaces == 1 ? " has" : " have") + " mirror facets (roughness 0)");
  if (c.mirrorMeshes > 0)
    add(count(c.mirrorMeshes, "mesh", "meshes") + (c.mirrorMeshes == 1 ? " has" : " have") +
        " a mirror material");
  if (c.transmissiveMaterials > 0)
    add(count(c.transmissiveMaterials, "material", "materials") +
        (c.transmissiveMaterials == 1 ? " transmits" : " transmit") +
        " (opacity < 1 without opacityThreshold)");
  const std::string budget = "the bounce budget groove:maxDepth is 0";
  decide(plan, st, Effect::Indirect, specular > 0 && st.maxDepth > 0,
         what + ": specular chains of up to " + std::to_string(st.maxDepth) +
             " bounces (section 6.1 in the grooves, 6.2 scene rays)",
         specular == 0 ? "no material is a mirror (roughness 0) or transmits (opacity < 1)"
                       : budget);
  decide(plan, st, Effect::Transmission,
         c.transmissiveMaterials > 0 && st.maxDepth > 0 && plan.enabled(Effect::Indirect),
         count(c.transmissiveMaterials, "material", "materials") +
             (c.transmissiveMaterials == 1 ? " transmits" : " transmit") +
             ": refraction gain 1 - opacity, index ior (section 6.1, Et)",
         c.transmissiveMaterials == 0
             ? "no material transmits (opacity < 1 without opacityThreshold)"
         : st.maxDepth == 0 ? budget
                            : "indirect is switched off, and transmission is part of it");
  decide(plan, st, Effect::GlossyIndirect,
         c.glossySurfaces > 0 && st.glossyDirections > 0 && st.maxDepth > 0,
         surfaces_have(c.glossySurfaces, "glossy materials (0 < roughness, opaque)") + ": " +
             count(size_t(st.glossyDirections), "direction", "directions") +
             " sampled from the lobe per facet portion or hit at a chain's first bounce, one "
             "after, within " + std::to_string(st.maxDepth) + " bounces (section 6.3)",
         c.glossySurfaces == 0 ? "no surface is glossy (0 < roughness, opaque)"
         : st.glossyDirections == 0
             ? "groove:glossyDirections is 0: glossy surfaces are lit directly only"
             : budget);
}

}  // namespace furrow
