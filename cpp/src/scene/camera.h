// A UsdGeomCamera reduced to what ray generation needs. The Python camera
// adapter conforms the aperture to the image aspect and converts USD's
// tenths-of-a-unit apertures into a window, exactly as Gf.Camera frames it.
#pragma once
#include "core/vec.h"

namespace furrow {

struct Ray {
  Vec3d org;
  Vec3d dir;  // unit length
  double tnear, tfar;
};

struct Camera {
  Xform camToWorld;       // camera looks down -Z, +Y up (USD convention)
  bool orthographic = false;
  // Window in camera space: on the plane z = -1 for perspective, in scene
  // units on z = 0 for orthographic. x in [left, right], y in [bottom, top].
  double left = -1, right = 1, bottom = -1, top = 1;
  double clipNear = 1, clipFar = 1e6;
  // Depth of field (perspective): a thin lens of this radius (scene units,
  // focal length / (2 fStop)) focused at focusDistance along -Z; 0 = pinhole.
  double lensRadius = 0, focusDistance = 1;

  // Ray through normalised screen coordinates sx, sy in [0, 1] (sx to the
  // right, sy downwards, (0, 0) = top-left corner of the image); lens: a
  // point in [0, 1)^2 mapped onto the lens (ignored by a pinhole).
  Ray generate(double sx, double sy, Vec2d lens = {0.5, 0.5}) const {
    const double x = left + (right - left) * sx;
    const double y = top - (top - bottom) * sy;
    Ray r;
    if (orthographic) {
      r.org = camToWorld.point({x, y, 0.0});
      r.dir = normalize(camToWorld.vector({0.0, 0.0, -1.0}));
      r.tnear = clipNear;
      r.tfar = clipFar;
    } else {
      const Vec3d local{x, y, -1.0};
      const double len = length(local);
      const Vec3d w = camToWorld.vector(local);
      const double scale = length(w) / len;  // cam-to-world may scale
      r.org = camToWorld.point({0.0, 0.0, 0.0});
      r.dir = normalize(w);
      if (lensRadius > 0) {  // through a point of the lens, towards the focused point
        const double rr = lensRadius * std::sqrt(lens.x), phi = 2 * kPi * lens.y;
        const Vec3d onLens{rr * std::cos(phi), rr * std::sin(phi), 0.0};
        r.org = camToWorld.point(onLens);
        r.dir = normalize(camToWorld.vector(local * focusDistance - onLens));
      }
      // Clipping planes bound depth along -Z, not distance along the ray.
      r.tnear = clipNear * len * scale;
      r.tfar = clipFar * len * scale;
    }
    return r;
  }
};

}  // namespace furrow
