// fuzz_gltf — the glTF loader (tinygltf, then softvs's own validation) on arbitrary .gltf and .glb
// files. The first byte picks the kind (even: model.gltf, odd: model.glb); the rest is the file.
// It sits next to a fixed buffer.bin (the one triangle of seeds/gltf/external_buffer.gltf), so a
// .gltf can reach external buffers as well as data URIs. A SceneError is a rejection, as softvs
// reports it; anything else escaping, or a sanitizer report, is a bug.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <vector>

#include "fuzz_util.hpp"
#include "scenes/gltf.hpp"

namespace {

// 128 bytes: positions (float3 x3) at 0, normals (float3 x3) at 36, u16 indices at 72 (padded to
// 80), normalized u8 RGBA colours at 80, float2 texcoords at 92, u32 indices at 116.
std::vector<unsigned char> buffer_bin() {
    std::vector<unsigned char> b(128, 0);
    auto put = [&](std::size_t at, const auto& v) { std::memcpy(b.data() + at, &v, sizeof v); };
    const float positions[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
    const float normals[9] = {0, 0, 1, 0, 0, 1, 0, 0, 1};
    const std::uint16_t indices16[3] = {0, 1, 2};
    const std::uint8_t colours[12] = {255, 0, 0, 255, 0, 255, 0, 255, 0, 0, 255, 255};
    const float texcoords[6] = {0, 0, 1, 0, 0, 1};
    const std::uint32_t indices32[3] = {0, 1, 2};
    put(0, positions), put(36, normals), put(72, indices16), put(80, colours), put(92, texcoords),
        put(116, indices32);
    return b;
}

const std::filesystem::path& work_dir() {
    static const std::filesystem::path dir = [] {
        std::filesystem::path d = softvs::fuzz::make_temp_dir("gltf");
        const std::vector<unsigned char> b = buffer_bin();
        std::ofstream(d / "buffer.bin", std::ios::binary)
            .write(reinterpret_cast<const char*>(b.data()), std::streamsize(b.size()));
        return d;
    }();
    return dir;
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
    work_dir();
    return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    if (size == 0) return 0;
    const std::filesystem::path file = work_dir() / ((data[0] & 1) ? "model.glb" : "model.gltf");
    {
        std::FILE* f = std::fopen(file.c_str(), "wb");
        if (!f) std::abort();
        if (size > 1 && std::fwrite(data + 1, 1, size - 1, f) != size - 1) std::abort();
        std::fclose(f);
    }
    try {
        softvs::scenes::GltfOptions options;
        options.limits = softvs::fuzz::limits();
        softvs::scenes::load_gltf(file, options);
    } catch (const softvs::scenes::SceneError&) {
    }
    std::filesystem::remove(file);
    return 0;
}
