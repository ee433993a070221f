// scene.hpp — a scene as softvs draws it, and the JSON scene format it is loaded from
// (documented in scenes/README.md, schema in scenes/scene.schema.json).
#pragma once

#include <filesystem>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "rasterizer/draw.hpp"

namespace softvs::scenes {

// A bad scene file: the message names the file and the key path, and says what was expected.
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

struct Camera {
    hlsl::double3 eye{0, 0, -4}, target{0, 0, 0}, up{0, 1, 0};
    double fov_y_degrees = 60, z_near = 0.1, z_far = 100;
    bool right_handed = true;  // glTF and lpbench are right-handed; D3DX offers both
};

struct Light {
    hlsl::double3 direction{0, 0, 1};  // the direction the light travels, normalised at load
    hlsl::double3 diffuse{1, 1, 1}, ambient{0.2, 0.2, 0.2};
};

struct Material {
    hlsl::double3 ambient{0.8, 0.8, 0.8}, diffuse{0.8, 0.8, 0.8}, emissive{0, 0, 0};
};

struct Object {
    std::string name;
    std::shared_ptr<const Mesh> mesh;
    hlsl::double4x4 world{1.0};
    Material material;
    std::string program;
};

// Which faces are discarded: the back faces (default), the front faces, or none. Front faces are
// the ones wound counter-clockwise seen from outside in a right-handed world (all softvs meshes).
enum class Cull { back, front, none };

struct Scene {
    std::string source;  // the file it came from, for messages
    int width = 640, height = 480;
    hlsl::double4 background{0, 0, 0, 1};
    Camera camera;
    Light light;
    Cull cull = Cull::back;
    std::vector<Object> objects;
};

Scene load_scene(const std::filesystem::path& file);
Scene parse_scene(const std::string& json_text, const std::string& source_name);

}  // namespace softvs::scenes
