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
// lpbench's fill test: `layers` camera-facing quads (world = identity) for a camera at (0, 0, -distance)
// looking along +Z with vertical fov `fov_y` (radians) into an image of `aspect` = width / height.
// Quad k lies in the plane z = 0.1k with half-height hh = 0.95 (distance + 0.1k) tan(fov_y / 2) and
// half-width hh * aspect, so every quad covers the same centred 95% x 95% of the image. Corners
// (x, y) = (1,-1), (-1,-1), (-1,1), (1,1), "pillow" normals normalize(0.5x, 0.5y, -1), triangles
// (0,1,2), (0,2,3). Back to front draws k = layers - 1 first (every layer passes the depth test).
Mesh make_fill_quads(int layers, double distance, double fov_y, double aspect, bool back_to_front);

}  // namespace softvs::scenes
