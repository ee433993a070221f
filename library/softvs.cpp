#include "softvs/softvs.hpp"

#include "tools/image_io.hpp"

namespace softvs {

Scene load_scene(const std::filesystem::path& file) { return scenes::load_scene(file); }

Image render(const Scene& scene, const RenderOptions& options) {
    return Image(scenes::render_scene(scene, options).target);
}

void save(const Image& image, const std::filesystem::path& file) { write_color(file, image.target()); }

}  // namespace softvs
