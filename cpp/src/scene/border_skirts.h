// Section 8 of the paper leaves silhouettes to the geometry: a groove that
// runs off a mesh's UV border cuts an open notch into its edge, and a view
// from outside the border at a grazing angle sees into it below the edge.
// A skirt hangs from every border edge of a grooved world mesh, on the side
// the grooves cut into and as deep as they go: a camera ray that meets it
// has passed below the edge, where only a notch can be (render/notch_hit.h
// shades what it sees there).
#pragma once
#include <vector>

#include "core/vec.h"
#include "scene/mesh.h"

namespace furrow {

struct Scene;

// One border edge a -> b of mesh `mesh` and its skirt, the quad a, b,
// b + down, a + down.
struct SkirtEdge {
  Vec3d a, b;
  Vec3d down;    // into the surface (against its outward normal), the grooves' deepest
  Vec3d inward;  // unit, in the surface's plane, from the edge towards the mesh
  int mesh = -1;
};

// The skirts of the grooved world meshes whose grooves cut below the
// surface: the edges of their faces (a subdivision surface's cage faces)
// that no other face shares. The outward side is the authored normals'
// where the mesh has them, else the winding's (as the renderer takes it).
// Depth: the surface's deepest groove (UV units) times the face's world
// length per UV unit, with 5% to spare.
std::vector<SkirtEdge> borderSkirts(const Scene& scene);

}  // namespace furrow
