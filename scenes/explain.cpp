#include "explain.hpp"

#include <charconv>
#include <cmath>
#include <numbers>
#include <sstream>
#include <variant>

#include <nlohmann/json.hpp>

#include "rasterizer/normal_matrix.hpp"
#include "rasterizer/stage2_clip.hpp"
#include "rasterizer/stage3_setup.hpp"
#include "scene_error.hpp"

namespace softvs::scenes {

namespace {
std::size_t find_object(const Scene& scene, const std::string& object) {
    for (std::size_t i = 0; i < scene.objects.size(); ++i)
        if (scene.objects[i].name == object) return i;
    std::size_t index = 0;
    const auto [end, ec] = std::from_chars(object.data(), object.data() + object.size(), index);
    if (ec != std::errc() || end != object.data() + object.size() || index >= scene.objects.size())
        throw SceneError(scene.source + ": no object \"" + object + "\" (give its name or an index below " +
                         std::to_string(scene.objects.size()) + ")");
    return index;
}

// An edge from vertex v of the first triangle that uses it, or nothing.
std::optional<hlsl::double3> edge_from(const Mesh& mesh, std::size_t v) {
    return std::visit(
        [&](const auto& ib) -> std::optional<hlsl::double3> {
            for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
                for (int k = 0; k < 3; ++k) {
                    auto at = [&](std::size_t i) -> std::size_t {
                        if constexpr (std::is_same_v<std::decay_t<decltype(ib)>, std::monostate>)
                            return i;
                        else
                            return ib[i];
                    };
                    if (at(3 * t + std::size_t(k)) != v) continue;
                    const std::size_t other = at(3 * t + std::size_t((k + 1) % 3));
                    return hlsl::double3(mesh.positions[other]) - hlsl::double3(mesh.positions[v]);
                }
            return std::nullopt;
        },
        mesh.indices);
}

hlsl::double3 mul3(const hlsl::double3& v, const hlsl::double4x4& m) {
    return hlsl::mul(v, hlsl::double3x3(m));  // a row vector by the upper 3x3: no translation
}

// The lesson's comparison (see explain.hpp), in double.
void compare_normals(const Mesh& mesh, std::size_t vertex, VertexExplanation& e) {
    e.has_normal = true;
    e.normal = hlsl::double3(mesh.normals[vertex]);
    e.normal_by_world = glm::normalize(mul3(e.normal, e.world));
    e.normal_by_wit = glm::normalize(mul3(e.normal, e.wit));
    const double c = std::clamp(glm::dot(e.normal_by_world, e.normal_by_wit), -1.0, 1.0);
    e.angle_degrees = std::acos(c) * 180 / std::numbers::pi;
    if (const auto edge = edge_from(mesh, vertex)) {
        const double nn = glm::dot(e.normal, e.normal);
        e.tangent = *edge - e.normal * (glm::dot(*edge, e.normal) / nn);  // in the tangent plane
        if (glm::dot(e.tangent, e.tangent) > 0) {
            e.has_tangent = true;
            e.tangent = glm::normalize(e.tangent);
            e.tangent_by_world = glm::normalize(mul3(e.tangent, e.world));
            e.tangent_dot_world_normal = glm::dot(e.tangent_by_world, e.normal_by_world);
            e.tangent_dot_wit_normal = glm::dot(e.tangent_by_world, e.normal_by_wit);
        }
    }
}
}  // namespace

VertexExplanation explain_vertex(const Scene& scene, const RenderOptions& options, const std::string& object,
                                 std::size_t vertex) {
    const int width = options.width > 0 ? options.width : scene.width;
    const int height = options.height > 0 ? options.height : scene.height;
    const std::size_t k = find_object(scene, object);
    const std::vector<SceneDraw> draws = scene_draws(scene, options, width, height);
    const SceneDraw& d = draws[k];
    if (vertex >= d.mesh->vertex_count())
        throw SceneError(scene.source + ": object \"" + scene.objects[k].name + "\" has " +
                         std::to_string(d.mesh->vertex_count()) + " vertices; there is no vertex " +
                         std::to_string(vertex));
    VertexExplanation e;
    e.scene = scene.source, e.object = scene.objects[k].name, e.object_index = k, e.vertex = vertex;
    e.program = d.program->name;
    e.arithmetic = d.raster.arithmetic == Arithmetic::float64      ? "double"
                   : d.raster.arithmetic == Arithmetic::fast_rsqrt ? "fast_rsqrt"
                                                                   : "float";
    e.world = d.state.world;
    e.world_inverse = glm::inverse(d.state.world);
    e.wit = normal_matrix(d.state.world, d.state.normal_method);
    e.wvp = hlsl::mul(hlsl::mul(d.state.world, d.state.view), d.state.proj);
    e.trace = d.program->trace_vertex({d.state, d.globals, *d.mesh, d.raster}, vertex);
    if (!d.mesh->normals.empty()) compare_normals(*d.mesh, vertex, e);

    // What the vertex stage computes of its output for setup (draw.hpp), with the same functions.
    const Viewport vp{width,
                      height,
                      0,
                      0,
                      fixed::Grid::with_bits(d.raster.raster.subpixel_bits),
                      d.raster.raster.float_edges};
    const GuardBand guard = GuardBand::for_viewport(width, height, vp.grid.guard_window);
    std::copy_n(e.trace.shaded.begin(), 4, e.clip);
    e.outcode = outcode(e.clip, guard);
    for (int i = 0; i < 3; ++i) e.ndc[i] = double(e.clip[i]) / double(e.clip[3]);
    const WindowVertex w = to_window(e.clip, vp);
    e.window_valid = w.valid, e.fixed_x = w.X, e.fixed_y = w.Y, e.window_z = w.z;
    e.subpixel_bits = vp.grid.bits;
    return e;
}

namespace {
// The shortest text that reads back as the same float (or double, for double values).
std::string number(double v, bool is_double) {
    char buf[64];
    const auto r =
        is_double ? std::to_chars(buf, buf + sizeof buf, v) : std::to_chars(buf, buf + sizeof buf, float(v));
    return std::string(buf, r.ptr);
}

std::string numbers(const std::vector<double>& v, bool is_double) {
    std::string s = v.size() == 1 ? "" : "(";
    for (std::size_t i = 0; i < v.size(); ++i) {
        if (i > 0) s += ", ";
        s += number(v[i], is_double);
    }
    return v.size() == 1 ? s : s + ")";
}

std::string vec(const hlsl::double3& v) { return numbers({v.x, v.y, v.z}, true); }

// A matrix, one HLSL row a line (glm column r), the rows after the first indented by `indent`.
std::string rows(const std::vector<double>& n, std::size_t columns, bool is_double, std::size_t indent) {
    std::string s;
    for (std::size_t r = 0; r * columns < n.size(); ++r) {
        if (r > 0) s += "\n" + std::string(indent, ' ');
        s += numbers({n.begin() + std::ptrdiff_t(r * columns), n.begin() + std::ptrdiff_t((r + 1) * columns)},
                     is_double);
    }
    return s;
}
std::string rows(const hlsl::double4x4& m, std::size_t indent) {
    std::vector<double> n;
    for (int r = 0; r < 4; ++r)
        for (int c = 0; c < 4; ++c) n.push_back(m[r][c]);
    return rows(n, 4, true, indent);
}

constexpr std::size_t kNameColumn = 26, kTypeColumn = 10;
std::string padded(const std::string& s, std::size_t width) {
    return s + std::string(s.size() < width ? width - s.size() : 1, ' ');
}

void print(std::ostringstream& s, const std::vector<NamedValue>& values) {
    for (const NamedValue& v : values) {
        const bool is_double = v.type.rfind("double", 0) == 0;
        s << "  " << padded(v.name, kNameColumn - 2) << padded(v.type, kTypeColumn);
        if (v.dims.size() == 2)
            s << rows(v.numbers, v.dims[1], is_double, kNameColumn + kTypeColumn);
        else
            s << numbers(v.numbers, is_double);
        s << "\n";
    }
}

std::string outcode_text(std::uint32_t code) {
    if (code == 0) return "0: inside the view volume and the guard band";
    return std::to_string(code) + ": outside a clipping plane (bits: stage2_clip.hpp)";
}
}  // namespace

std::string to_text(const VertexExplanation& e) {
    std::ostringstream s;
    s << e.scene << ": object " << e.object_index << " \"" << e.object << "\", vertex " << e.vertex
      << ", program " << e.program << " (" << e.arithmetic << " arithmetic)\n\n";
    s << "Inputs (the vertex buffer):\n";
    print(s, e.trace.inputs);
    s << "\nOn the CPU, in double (HLSL rows; translation in the last row):\n";
    const std::size_t at = kNameColumn + kTypeColumn;
    s << "  " << padded("World", at - 2) << rows(e.world, at) << "\n"
      << "  " << padded("World^-1", at - 2) << rows(e.world_inverse, at) << "\n"
      << "  " << padded("g_WIT = (World^-1)^T", at - 2) << rows(e.wit, at) << "\n"
      << "  " << padded("g_WVP = World View Proj", at - 2) << rows(e.wvp, at) << "\n";
    s << "\nGlobals, as the program received them:\n";
    print(s, e.trace.globals);
    if (e.has_normal) {
        s << "\nThe normal (double, normalised):\n"
          << "  normal x World          " << vec(e.normal_by_world) << "\n"
          << "  normal x g_WIT          " << vec(e.normal_by_wit) << "\n"
          << "  angle between them      " << number(e.angle_degrees, true) << " degrees\n";
        if (e.has_tangent)
            s << "  tangent t (object)      " << vec(e.tangent) << "\n"
              << "  t x World               " << vec(e.tangent_by_world) << "\n"
              << "  (t x World) . N_World   " << number(e.tangent_dot_world_normal, true) << "\n"
              << "  (t x World) . N_WIT     " << number(e.tangent_dot_wit_normal, true)
              << "   (perpendicular: g_WIT keeps the normal normal to the surface)\n";
    }
    s << "\nThe program's own values (observe):\n";
    if (e.trace.observed.empty()) s << "  (none: the program observes nothing)\n";
    print(s, e.trace.observed);
    s << "\nOutputs:\n";
    print(s, e.trace.outputs);
    const double one = double(std::int64_t(1) << e.subpixel_bits);
    s << "\nAfter the vertex stage:\n"
      << "  clip (x, y, z, w)       " << numbers({e.clip[0], e.clip[1], e.clip[2], e.clip[3]}, false) << "\n"
      << "  outcode                 " << outcode_text(e.outcode) << "\n"
      << "  NDC (x/w, y/w, z/w)     " << numbers({e.ndc[0], e.ndc[1], e.ndc[2]}, true) << "\n";
    if (e.window_valid) {
        auto axis = [&](std::int32_t v) {
            const std::int64_t pixel = std::int64_t(v) >> e.subpixel_bits,
                               sub = std::int64_t(v) - pixel * std::int64_t(one);
            return std::to_string(v) + " = pixel " + std::to_string(pixel) + " + " + std::to_string(sub) +
                   "/" + number(one, true);
        };
        s << "  window (snapped, px)    " << numbers({e.fixed_x / one, e.fixed_y / one, e.window_z}, true)
          << "\n"
          << "  fixed point, 1/" << number(one, true) << " px  X " << axis(e.fixed_x) << ", Y "
          << axis(e.fixed_y) << "\n";
    } else {
        s << "  window                  not snapped: w <= 0 or outside the grid's range (clipping decides)\n";
    }
    return s.str();
}

namespace {
nlohmann::json values_json(const std::vector<NamedValue>& values) {
    nlohmann::json a = nlohmann::json::array();
    for (const NamedValue& v : values)
        a.push_back({{"name", v.name}, {"type", v.type}, {"dims", v.dims}, {"values", v.numbers}});
    return a;
}
nlohmann::json matrix_json(const hlsl::double4x4& m) {
    nlohmann::json a = nlohmann::json::array();
    for (int r = 0; r < 4; ++r) a.push_back({m[r][0], m[r][1], m[r][2], m[r][3]});
    return a;
}
nlohmann::json vec_json(const hlsl::double3& v) { return {v.x, v.y, v.z}; }
}  // namespace

std::string to_json(const VertexExplanation& e) {
    nlohmann::json j;
    j["scene"] = e.scene;
    j["object"] = {{"index", e.object_index}, {"name", e.object}};
    j["vertex"] = e.vertex;
    j["program"] = e.program;
    j["arithmetic"] = e.arithmetic;
    j["inputs"] = values_json(e.trace.inputs);
    j["cpu"] = {{"world", matrix_json(e.world)},
                {"world_inverse", matrix_json(e.world_inverse)},
                {"g_WIT", matrix_json(e.wit)},
                {"g_WVP", matrix_json(e.wvp)}};
    j["globals"] = values_json(e.trace.globals);
    if (e.has_normal) {
        j["normal"] = {{"object", vec_json(e.normal)},
                       {"by_world", vec_json(e.normal_by_world)},
                       {"by_wit", vec_json(e.normal_by_wit)},
                       {"angle_degrees", e.angle_degrees}};
        if (e.has_tangent)
            j["normal"]["tangent"] = {{"object", vec_json(e.tangent)},
                                      {"by_world", vec_json(e.tangent_by_world)},
                                      {"dot_world_normal", e.tangent_dot_world_normal},
                                      {"dot_wit_normal", e.tangent_dot_wit_normal}};
    }
    j["observed"] = values_json(e.trace.observed);
    j["outputs"] = values_json(e.trace.outputs);
    j["shaded"] = e.trace.shaded;
    nlohmann::json after = {{"clip", {e.clip[0], e.clip[1], e.clip[2], e.clip[3]}},
                            {"outcode", e.outcode},
                            {"ndc", {e.ndc[0], e.ndc[1], e.ndc[2]}},
                            {"window_valid", e.window_valid},
                            {"subpixel_bits", e.subpixel_bits}};
    if (e.window_valid) {
        after["fixed"] = {e.fixed_x, e.fixed_y};
        after["window_z"] = e.window_z;
    }
    j["after_vertex_stage"] = after;
    return j.dump(1) + "\n";
}

}  // namespace softvs::scenes
