// procedural.hpp — meshes made from a few numbers.
//
// All are wound counter-clockwise seen from outside in a right-handed frame (the cross product
// (b - a) x (c - a) points outward), with unit normals computed in double and rounded to float.
// The sphere and torus follow ../shared/anchors/llvmpipe/README.md to the vertex, so that softvs
// and lpbench draw identical geometry.
#pragma once

#include "rasterizer/mesh.hpp"

namespace softvs::scenes {

// UV sphere of radius 1, poles on +-Y; U segments around, V from pole to pole (U >= 3, V >= 2).
Mesh make_uv_sphere(int u, int v);
// Torus around the Y axis, ring radius R, tube radius r; U segments around Y, V around the tube.
Mesh make_torus(int u, int v, double major_radius = 1.0, double minor_radius = 0.35);
// Axis-aligned cube centred at the origin with edge `size`, one flat normal per face (24 vertices).
Mesh make_cube(double size = 1.0);
// Square in the XZ plane centred at the origin, facing +Y, with n x n quads.
Mesh make_plane(double size = 1.0, int n = 1);

}  // namespace softvs::scenes
