// render.hpp — a whole scene through the pipeline: one draw per object, in order.
#pragma once

#include <string>
#include <vector>

#include "scene.hpp"

namespace softvs::scenes {

struct RenderOptions {
    int width = 0, height = 0;  // 0: the scene's own size
    unsigned threads = 0;       // 0: all hardware threads
    std::string program;        // non-empty: draw every object with this program instead
    std::string camera;         // a camera name or index, "auto", or "" for the scene's default
    ColorFormat format = ColorFormat::rgba8;
    Denormals denormals = Denormals::flush;
    int frames = 1;  // > 1: render the same frame again into the same target, to time warm frames
};

struct RenderResult {
    RenderTarget target;
    PipelineStats stats;           // of the last frame
    std::vector<double> frame_ms;  // each frame: clear + all draws, wall clock
};

// Throws SceneError for an unknown program, std::invalid_argument for a bad size or mesh.
RenderResult render(const Scene& scene, const RenderOptions& options);

// The object's state as its program will see it: matrices from the scene's camera, composed in
// double; the light and the material with alpha 1 (emissive alpha 0), as D3D9 samples set them.
ObjectState object_state(const Scene& scene, const Camera& camera, const Object& object, int width,
                         int height);

// Which on-screen winding to discard for this object: by the scene's cull mode and the camera's
// handedness, flipped for a mirroring world matrix (det < 0); none for a double-sided glTF material.
CullMode cull_mode(const Scene& scene, const Camera& camera, const Object& object);

}  // namespace softvs::scenes
