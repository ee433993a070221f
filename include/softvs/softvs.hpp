// softvs.hpp — softvs as a library: load a scene, render it in-process with your own vertex
// program, read the pixels, save the image. Everything a test of lighting needs is here:
//
//     #include <softvs/softvs.hpp>
//     struct BlinnPhong { ... In, Globals, Out, operator(), name ... };   // your file, HLSL-like
//     softvs::Scene scene = softvs::load_scene("sphere.json");
//     scene.globals.set("g_SpecularPower", 32.0f);                      // a user global
//     softvs::Image image = softvs::render(scene, BlinnPhong{});
//     softvs::save(image, "out.png");
//
// Namespace softvs; the HLSL layer is softvs::hlsl (float4, float4x4, mul, normalize, dot, saturate).
// docs/library.md describes the whole API. Headers outside include/softvs are the implementation.
#pragma once

#include <cstdint>
#include <filesystem>
#include <span>
#include <utility>

#include "scenes/render.hpp"
#include "vertex_programs/registry.hpp"

namespace softvs {

using scenes::LimitError;     // a file or render past a limit (a SceneError)
using scenes::Object;         // one draw: mesh, world matrix, material, program name, globals
using scenes::Quality;        // the speed/accuracy knobs
using scenes::RenderOptions;  // size, threads, camera, program, colour format and the knobs
using scenes::Scene;          // cameras, light, objects, scene-wide globals
using scenes::SceneError;     // a scene or glTF file that cannot be loaded, with file:line:column

// A scene file (.json) or a glTF model (.gltf, .glb), validated as the command line does.
// Throws SceneError (LimitError past the default limits).
Scene load_scene(const std::filesystem::path& file);

// A rendered image: colour (RGBA8 or float RGBA, RenderOptions::format) and depth.
class Image {
  public:
    explicit Image(RenderTarget target) : target_(std::move(target)) {}
    int width() const { return target_.width(); }
    int height() const { return target_.height(); }
    ColorFormat format() const { return target_.format(); }
    hlsl::float4 pixel(int x, int y) const { return target_.pixel(x, y); }  // RGBA in [0, 1] for RGBA8
    float depth(int x, int y) const { return target_.depth()[std::size_t(y) * width() + x]; }
    // The raw pixels, top row first, 4 channels: the buffer of the image's format (the other is empty).
    std::span<const float> float_pixels() const { return target_.color_f32(); }
    std::span<const std::uint8_t> rgba8_pixels() const { return target_.color_u8(); }
    const RenderTarget& target() const { return target_; }

  private:
    RenderTarget target_;
};

// Every object drawn with its own program (a shipped or registered one, by name).
// Throws SceneError, LimitError, GlobalsError or std::invalid_argument, before drawing anything.
Image render(const Scene& scene, const RenderOptions& options = {});

// Every object drawn with `program`: a plain program struct, or (render<POf>) a program template
// over the arithmetic, which also runs in double and fast-rsqrt arithmetic. Nothing is registered.
template <VertexProgram P>
Image render(const Scene& scene, const P&, const RenderOptions& options = {}) {
    static const Program program = make_program<P>();
    RenderOptions o = options;
    o.program_override = &program;
    return render(scene, o);
}
template <template <typename> typename POf>
Image render(const Scene& scene, const RenderOptions& options = {}) {
    static const Program program = make_program<POf>();
    RenderOptions o = options;
    o.program_override = &program;
    return render(scene, o);
}

// Writes the image (.png, .tif, .jpg: 8-bit; .exr: float): the file appears whole or not at all,
// and an existing one is replaced only by a complete image. PNG is written with libpng; the other
// formats load softvs's OpenImageIO module on first use. Throws std::runtime_error: an output that
// may not be written, a failed write, a module that cannot be loaded (its path and the reason).
void save(const Image& image, const std::filesystem::path& file);

// The image as an OpenImageIO ImageBuf: softvs/oiio.hpp (softvs::oiio).

}  // namespace softvs
