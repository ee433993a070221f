// fuzz_scene — the scene file parser on arbitrary text. A SceneError or std::invalid_argument is a
// rejection, as softvs reports it (exit 2); anything else escaping, or a sanitizer report, is a bug.
//
// Relative "gltf" paths resolve in a private copy of tests/gltf_cases (the dictionary names its
// files), so objects can load real models, and the copy cannot change under a long run.
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <stdexcept>
#include <string>

#include "fuzz_util.hpp"
#include "scenes/scene.hpp"

namespace {

const std::filesystem::path& base_dir() {
    static const std::filesystem::path dir = [] {
        std::filesystem::path d = softvs::fuzz::make_temp_dir("scene");
        for (const auto& e :
             std::filesystem::directory_iterator(softvs::fuzz::source_dir() / "tests/gltf_cases")) {
            const auto ext = e.path().extension();
            if (ext == ".gltf" || ext == ".glb")
                std::filesystem::copy_file(e.path(), d / e.path().filename());
        }
        return d;
    }();
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    base_dir();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    const std::string text(reinterpret_cast<const char*>(data), size);
    try {
        softvs::scenes::parse_scene(text, "fuzz.json", base_dir(), softvs::fuzz::limits());
    } catch (const softvs::scenes::SceneError&) {
    } catch (const std::invalid_argument&) {
    }
    return 0;
}
