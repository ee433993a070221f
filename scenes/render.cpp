#include "render.hpp"

#include <algorithm>
#include <chrono>

#include "vertex_programs/registry.hpp"

namespace softvs::scenes {

ObjectState object_state(const Scene& scene, const Camera& camera, const Object& object, int width,
                         int height) {
    ObjectState s;
    s.world = object.world;
    s.view = camera.view;
    s.proj = projection(camera, double(width) / height);
    s.eye = camera.eye;
    s.light_dir = scene.light.direction;
    s.light_diffuse = hlsl::double4(scene.light.diffuse, 1.0);
    s.light_ambient = hlsl::double4(scene.light.ambient, 1.0);
    s.mat_diffuse = hlsl::double4(object.material.diffuse, 1.0);
    s.mat_ambient = hlsl::double4(object.material.ambient, 1.0);
    s.mat_emissive = hlsl::double4(object.material.emissive, 0.0);
    return s;
}

CullMode cull_mode(const Scene& scene, const Camera& camera, const Object& object) {
    if (scene.cull == Cull::none || object.double_sided) return CullMode::none;
    // softvs meshes are counter-clockwise seen from outside in a right-handed world. A right-handed
    // camera shows them counter-clockwise on screen, a left-handed one mirrors them to clockwise.
    const bool front_is_ccw = camera.right_handed;
    const bool cull_ccw = (scene.cull == Cull::back) != front_is_ccw;
    const CullMode mode = cull_ccw ? CullMode::counter_clockwise : CullMode::clockwise;
    return glm::determinant(hlsl::double3x3(object.world)) < 0 ? mirrored(mode) : mode;
}

RenderResult render(const Scene& scene, const RenderOptions& options) {
    const int width = options.width > 0 ? options.width : scene.width;
    const int height = options.height > 0 ? options.height : scene.height;
    // Resolve every program and the per-object state before touching the target.
    struct Draw {
        const programs::ProgramEntry* program;
        ObjectState state;
        RasterState raster;
        const Mesh* mesh;
    };
    const Camera camera = choose_camera(scene, options.camera, double(width) / height);
    std::vector<Draw> draws;
    for (const Object& object : scene.objects) {
        const std::string& name = options.program.empty() ? object.program : options.program;
        const programs::ProgramEntry* program = programs::find(name);
        if (!program) throw SceneError("unknown program \"" + name + "\"; known: " + programs::names());
        RasterState raster;
        raster.cull = cull_mode(scene, camera, object);
        draws.push_back(
            {program, object_state(scene, camera, object, width, height), raster, object.mesh.get()});
    }

    RenderResult result{RenderTarget(width, height, options.format), {}, {}};
    ThreadPool pool(options.threads, options.denormals);
    Frame frame(result.target, pool);  // all objects are rasterized together, band by band
    for (int n = 0; n < std::max(1, options.frames); ++n) {
        const auto t0 = std::chrono::steady_clock::now();
        clear(result.target, hlsl::float4(scene.background), 1.0f, pool);
        for (const Draw& d : draws) d.program->add_to(frame, d.state, *d.mesh, d.raster);
        result.stats = frame.finish();
        result.frame_ms.push_back(
            std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
    }
    return result;
}

}  // namespace softvs::scenes
