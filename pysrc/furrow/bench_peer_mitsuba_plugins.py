"""furrow's BSDF and direct-lighting integrator as Mitsuba 3 plugins, for
`furrow bench accuracy --peer mitsuba` (bench_peer_mitsuba.py). Imported
only once Mitsuba's llvm_ad_rgb variant is set: Dr.Jit traces these
Python methods once per render into the same compiled kernel as Mitsuba's
own C++ plugins, so they cost no Python per sample.
"""
import drjit as dr
import mitsuba as mi

DIFFUSE, SPECULAR = 0, 1  # BSDFContext.component of the two lobes


class PreviewSurfaceBSDF(mi.BSDF):
    """UsdPreviewSurface as cpp/src/scene/preview_surface.h evaluates it:
    Lambert diffuse times (1 - F), GGX with alpha = roughness^2,
    Schlick-Smith G with k = alpha / 2, Schlick Fresnel between f0 and f90;
    reflected radiance per unit irradiance, cosine included (Mitsuba's eval
    convention too). Two-sided, as furrow renders every surface. The
    parameters are bench_peer_mitsuba.bsdf_parameters'."""

    def __init__(self, props):
        mi.BSDF.__init__(self, props)
        self.diffuse = mi.Color3f(props["diffuse"])
        self.f0 = mi.Color3f(props["f0"])
        self.f90 = mi.Color3f(props["f90"])
        self.roughness = props["roughness"]
        both = mi.BSDFFlags.FrontSide | mi.BSDFFlags.BackSide
        self.m_components = [mi.BSDFFlags.DiffuseReflection | both,
                             mi.BSDFFlags.GlossyReflection | both]
        self.m_flags = self.m_components[0] | self.m_components[1]

    def eval(self, ctx, si, wo, active=True):
        # The local frame's +z is the surface normal; a back face is seen
        # as its front (both directions mirrored through the surface).
        flip = si.wi.z < 0
        e = mi.Vector3f(si.wi.x, si.wi.y, dr.abs(si.wi.z))
        light = mi.Vector3f(wo.x, wo.y, dr.select(flip, -wo.z, wo.z))
        n_e, n_l = e.z, light.z
        valid = active & (n_l > 0) & (n_e > 0)
        h = dr.normalize(e + light)
        m = dr.maximum(0.0, 1.0 - dr.maximum(0.0, dr.dot(e, h)))
        fresnel = self.f0 + (self.f90 - self.f0) * (m * m * m * m * m)
        diffuse = self.diffuse * (1.0 - fresnel) * n_l
        alpha = self.roughness * self.roughness
        a2 = alpha * alpha
        # sin^2 + cos^2 a2, as preview_surface.h writes GGX's denominator.
        d = h.x * h.x + h.y * h.y + h.z * h.z * a2
        k = alpha * 0.5
        g = (n_e / (n_e * (1.0 - k) + k)) * (n_l / (n_l * (1.0 - k) + k))
        specular = fresnel * (a2 / (dr.pi * d * d) * g / (4.0 * n_e))
        value = dr.select(ctx.component == DIFFUSE, diffuse,
                          dr.select(ctx.component == SPECULAR, specular, diffuse + specular))
        return dr.select(valid, value, 0.0)

    def to_string(self):
        return "FurrowPreviewSurface[]"


class DirectIntegrator(mi.SamplingIntegrator):
    """Direct lighting as furrow's geometry method computes it on these
    stages: at the camera ray's hit, every light sampled once with a shadow
    ray; each light's diffuse and specular lobes weighted by its UsdLux
    inputs:diffuse / inputs:specular (`lobes`: emitter id -> (kd, ks), set
    after the scene is loaded)."""

    def __init__(self, props):
        mi.SamplingIntegrator.__init__(self, props)
        self.lobes = {}

    def sample(self, scene, sampler, ray, medium=None, active=True):
        si = scene.ray_intersect(ray, active)
        valid = active & si.is_valid()
        bsdf = si.bsdf(ray)
        result = mi.Color3f(0.0)
        # Shadow rays leave from furrow's self-intersection offset
        # (cpp/src/render/direct_lighting.cpp: max(|p|, 1) 1e-5 along the
        # geometric normal, on the viewer's side), not Mitsuba's spawn_ray
        # offset ((1 + |p|) ~1e-4): that lifts them above fig14's shallow
        # grooves and misses part of their self-shadowing.
        ng = dr.select(dr.dot(si.n, ray.d) > 0, -si.n, si.n)
        mag = dr.maximum(dr.max(dr.abs(si.p)), 1.0)
        origin = si.p + ng * (mag * 1e-5)
        for emitter in scene.emitters():
            kd, ks = self.lobes[emitter.id()]
            ds, weight = emitter.sample_direction(si, sampler.next_2d(valid), valid)
            lit = valid & (ds.pdf != 0)
            shadow = mi.Ray3f(origin, ds.d)
            shadow.maxt = ds.dist * (1.0 - 1e-6)
            lit &= ~scene.ray_test(shadow, lit)
            wo = si.to_local(ds.d)
            f = mi.Color3f(0.0)
            for lobe, factor in ((DIFFUSE, kd), (SPECULAR, ks)):
                if factor > 0:
                    ctx = mi.BSDFContext()
                    ctx.component = lobe
                    f += factor * bsdf.eval(ctx, si, wo, lit)
            result += dr.select(lit, f * weight, 0.0)
        return result, valid, []

    def aov_names(self):
        return []

    def to_string(self):
        return "FurrowDirect[]"


def register():
    mi.register_bsdf("furrow_preview_surface", PreviewSurfaceBSDF)
    mi.register_integrator("furrow_direct", DirectIntegrator)
