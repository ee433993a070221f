// gltf.hpp — glTF 2.0 models (.gltf with external or embedded buffers, .glb) through tinygltf.
//
// What is read, and how:
//   - the default scene (or `scene`), its whole node hierarchy with TRS and `matrix` nodes, every mesh
//     and primitive; primitives of a mode other than TRIANGLES are skipped with a note;
//   - POSITION, NORMAL, COLOR_0, TEXCOORD_0 (float, or normalized u8/u16 where the spec allows),
//     u8/u16/u32 indices or none, interleaved buffer views (byteStride), sparse accessors;
//   - normals absent: flat normals, one per triangle, as the spec requires;
//   - a node whose world matrix has det < 0 mirrors: the pipeline flips the cull winding for it and
//     g_WIT keeps its normals outward (the spec's "Instantiation" rule);
//   - materials: baseColorFactor -> material diffuse and ambient (times COLOR_0 per vertex, when
//     present), emissiveFactor -> emissive, doubleSided -> no culling; textures are out of scope
//     (one note says so);
//   - cameras: perspective (infinite when zfar is absent) and orthographic, from camera nodes;
//   - KHR_lights_punctual directional lights: the first becomes the scene's light.
// Everything is validated before use: accessor, buffer view and buffer bounds, component types and
// element types against the spec, index values against the vertex count, NaN/Inf positions, node
// cycles. A bad file is a SceneError naming the file and the JSON path ("accessors[3].count").
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "scene.hpp"

namespace softvs::scenes {

struct GltfOptions {
    int scene = -1;    // -1: the file's default scene (or scene 0)
    std::string node;  // non-empty: only this node (by name) and its children
    std::string program = "lambert_wit";
};

struct GltfContent {
    std::vector<Object> objects;  // one per primitive instance, world matrices composed in double
    std::vector<Camera> cameras;  // in node order
    std::optional<Light> light;   // the first directional KHR_lights_punctual light
    std::vector<std::string> notes;
};

GltfContent load_gltf(const std::filesystem::path& file, const GltfOptions& options);

}  // namespace softvs::scenes
