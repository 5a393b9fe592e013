// Section 6.3 (not in the paper): glossy and diffuse inter-reflection by
// directions sampled from a material's UsdPreviewSurface lobe, with the
// sampler that plain surfaces use for multiple importance sampling
// (scene/bsdf_sampling.h) and the BRDF that lights are evaluated with
// (evalPreviewSurface), so that a sampled direction's weight
// f cos / pdf is that of the very lobe the lights see.
#pragma once
#include "core/rng.h"
#include "grooves/facet_optics.h"

namespace furrow {

// One direction wi from the lobe of m at unit normal n for the viewer at
// unit wo (any orthonormal frame), and its weight f(wo, wi) cos / pdf
// (diffuse and specular terms together). Always draws three numbers from
// rng (the stream stays aligned whatever happens); false when the sample
// falls below the surface or has no density.
bool sampleLobe(const PreviewSurface& m, const Vec3d& n, const Vec3d& wo, Rng& rng, Vec3d& wi,
                Vec3d& weight);

// The same in texture space (U, V, W) with the metric G (facet_optics.h):
// the lobe around the facet of covector normal N for light leaving towards
// -D (D: the direction the beam arrived in), sampled in a frame that is
// orthonormal for G, so that the lobe is the world's. dir is G-unit.
bool sampleLobe(const PreviewSurface& m, const TextureMetric& metric, const Vec3d& N,
                const Vec3d& D, Rng& rng, Vec3d& dir, Vec3d& weight);

}  // namespace furrow
