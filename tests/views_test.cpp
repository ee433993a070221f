// Debug views (scenes/views.hpp), each on a scene built to check it: its pixels against what the
// scene's geometry says analytically (overdraw counts, depth, edges, clipping, culling), or against a
// program that colours the same quantity (normals, N.L); the command line's --view; and the contact
// sheet of `softvs compare` (tools/compare_sheet.hpp).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include <glm/gtc/matrix_inverse.hpp>

#include <softvs/softvs.hpp>
#include "rasterizer/draw.hpp"
#include "scenes/views.hpp"
#include "test_util.hpp"
#include "tools/compare_sheet.hpp"
#include "tools/image_io.hpp"

// A user's program colouring N.L as the ndotl view does: grey for N.L >= 0, blue below.
template <typename A = softvs::hlsl::Float>
struct NdotLColourOf {
    SOFTVS_ARITHMETIC(A)
    static constexpr const char* name = "ndotl_colour";
    struct In {
        float4 POSITION;
        float3 NORMAL;
    };
    struct Globals {
        float4x4 g_WVP, g_WIT;
        float3 g_LightDir;
    };
    struct Out {
        float4 SV_Position;
        float4 COLOR0;
    };
    Out operator()(const In& in, const Globals& g) const {
        using softvs::hlsl::mul, softvs::hlsl::dot;
        Out out;
        out.SV_Position = mul(in.POSITION, g.g_WVP);
        float3 N = normalize(mul(in.NORMAL, float3x3(g.g_WIT)));
        real d = dot(N, -g.g_LightDir);
        out.COLOR0 = d >= 0 ? float4(d, d, d, 1) : float4(0, 0, -d, 1);
        return out;
    }
};
SOFTVS_REGISTER_PROGRAM(NdotLColourOf);

namespace softvs::test {
namespace {

using hlsl::double3, hlsl::double4;
using scenes::View;

scenes::Scene scene_of(const std::string& objects, const std::string& cull = "none", int w = 96, int h = 64) {
    return scenes::parse_scene(R"({ "image": { "width": )" + std::to_string(w) + R"(, "height": )" +
                                   std::to_string(h) + R"(, "background": [0.2, 0.3, 0.4, 1] },
        "camera": { "eye": [0, 0, -4], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y_degrees": 60,
                    "near": 0.1, "far": 100, "handedness": "right" },
        "cull": ")" + cull + R"(", "objects": [)" +
                                   objects + "] }",
                               "views test");
}

// A plane (XZ, facing +Y) turned to face the camera at -Z, at (x, y, z).
std::string facing_plane(double size, int segments, double x, double y, double z, double tilt = -90) {
    return R"({ "name": "plane", "mesh": { "type": "plane", "size": )" + std::to_string(size) +
           R"(, "segments": )" + std::to_string(segments) +
           R"( }, "transform": { "rotate": { "axis": [1, 0, 0], "degrees": )" + std::to_string(tilt) +
           R"( }, "translate": [)" + std::to_string(x) + ", " + std::to_string(y) + ", " + std::to_string(z) +
           "] } }";
}

scenes::ViewImage view_of(const scenes::Scene& s, View view, const std::string& program = "") {
    scenes::RenderOptions o;
    o.format = ColorFormat::rgba32f, o.threads = 2, o.program = program;
    return scenes::render_view(s, o, view);
}

bool same(const float4& p, const float3& c) { return p.r == c.r && p.g == c.g && p.b == c.b; }

// The scene's geometry in double, independently of the pipeline: object space to window space.
struct Projection {
    hlsl::double4x4 wvp;
    int width, height;
    double3 window(const double3& p) const {  // x, y in pixels (y down), z = depth
        const double4 c = hlsl::mul(double4(p, 1.0), wvp);
        return {(c.x / c.w + 1) * 0.5 * width, (1 - c.y / c.w) * 0.5 * height, c.z / c.w};
    }
    double4 clip(const double3& p) const { return hlsl::mul(double4(p, 1.0), wvp); }
    // The point of the object's plane y = 0 seen at window position (x, y).
    double3 on_plane(double x, double y) const {
        const hlsl::double4x4 inv = glm::inverse(wvp);
        const double nx = 2 * x / width - 1, ny = 1 - 2 * y / height;
        const double4 a = hlsl::mul(double4(nx, ny, 0, 1), inv), b = hlsl::mul(double4(nx, ny, 1, 1), inv);
        const double3 pa = double3(a) / a.w, pb = double3(b) / b.w;
        return pa + (pb - pa) * (pa.y / (pa.y - pb.y));
    }
};

Projection projection_of(const scenes::Scene& s, std::size_t object) {
    const std::vector<scenes::SceneDraw> d = scenes::scene_draws(s, {}, s.width, s.height);
    const ObjectState& st = d[object].state;
    return {hlsl::mul(hlsl::mul(st.world, st.view), st.proj), s.width, s.height};
}

std::uint32_t index_of(const Mesh& m, std::size_t i) {
    return std::visit([&](const auto& ib) { return softvs::detail::index_at(ib, i); }, m.indices);
}

// Distance from p to the segment ab (2D).
double segment_distance(glm::dvec2 p, glm::dvec2 a, glm::dvec2 b) {
    const glm::dvec2 ab = b - a;
    const double t = std::clamp(glm::dot(p - a, ab) / glm::dot(ab, ab), 0.0, 1.0);
    return glm::length(p - (a + t * ab));
}

// Twice the signed area of (a, b, p): which side of ab the point p is on.
double side(glm::dvec2 a, glm::dvec2 b, glm::dvec2 p) {
    return (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
}

TEST(Overdraw, CountsTheFragmentsOfEveryQuadCoveringAPixel) {
    // Three squares facing the camera, overlapping in steps: counts 0 to 3, whatever the depth order.
    const scenes::Scene s = scene_of(facing_plane(2, 1, -0.6, 0, 0) + "," + facing_plane(2, 1, 0, 0.3, 1) +
                                     "," + facing_plane(2, 1, 0.6, -0.2, -1));
    const scenes::ViewImage v = view_of(s, View::overdraw);
    ASSERT_TRUE(v.scale);
    EXPECT_EQ(v.scale->high, 3);
    int checked = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const glm::dvec2 p(x + 0.5, y + 0.5);
            int count = 0;
            bool near_edge = false;
            for (std::size_t o = 0; o < 3; ++o) {
                const Projection pr = projection_of(s, o);
                glm::dvec2 c[4];
                const double3 corner[4] = {{-1, 0, -1}, {1, 0, -1}, {1, 0, 1}, {-1, 0, 1}};
                for (int k = 0; k < 4; ++k) c[k] = glm::dvec2(pr.window(corner[k]));
                bool inside = true;
                for (int k = 0; k < 4; ++k) {
                    const double e = side(c[k], c[(k + 1) % 4], p) / glm::length(c[(k + 1) % 4] - c[k]);
                    near_edge = near_edge || std::abs(e) < 0.01;
                    inside = inside && e * side(c[0], c[1], c[2]) > 0;
                }
                count += inside;
            }
            if (near_edge) continue;
            ++checked;
            const float3 expected = scenes::heat(count / 3.0);
            EXPECT_TRUE(same(v.image.pixel(x, y), expected)) << x << "," << y << ": expected " << count;
        }
    EXPECT_GT(checked, s.width * s.height * 9 / 10);
}

TEST(Depth, IsTheDepthOfTheAnalyticPlane) {
    // A square tilted away from the camera: its depth changes down the image.
    const scenes::Scene s = scene_of(facing_plane(3, 2, 0, 0, 0, -50));
    const scenes::ViewImage v = view_of(s, View::depth);
    ASSERT_TRUE(v.scale);
    const Projection pr = projection_of(s, 0);
    // The depth of the plane at each pixel centre it covers (well inside: no edge decides it).
    std::vector<std::pair<std::pair<int, int>, double>> inside;
    double lowest = INFINITY, highest = -INFINITY;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const double3 p = pr.on_plane(x + 0.5, y + 0.5);
            if (std::abs(p.x) > 1.5 + 0.05 || std::abs(p.z) > 1.5 + 0.05) {
                EXPECT_TRUE(same(v.image.pixel(x, y), float3(0))) << x << "," << y << ": the clear depth";
                continue;
            }
            if (std::abs(p.x) > 1.45 || std::abs(p.z) > 1.45) continue;
            const double z = pr.window(p).z;
            inside.push_back({{x, y}, z});
            lowest = std::min(lowest, z), highest = std::max(highest, z);
        }
    ASSERT_GT(inside.size(), 800u);
    // The ramp runs from the nearest to the farthest depth drawn; near the analytic extremes (the
    // drawn ones include pixels nearer the edges than those taken here).
    EXPECT_LE(v.scale->low, lowest + 1e-6);
    EXPECT_GE(v.scale->high, highest - 1e-6);
    EXPECT_NEAR(v.scale->high - v.scale->low, highest - lowest, 0.2 * (highest - lowest));
    for (const auto& [at, z] : inside) {
        const double t = (z - v.scale->low) / (v.scale->high - v.scale->low);
        EXPECT_NEAR(v.image.pixel(at.first, at.second).r, 1 - 0.8 * t, 1e-3) << at.first << "," << at.second;
    }
    // Nearer is brighter, by the analytic order of the pixels.
    const auto nearest =
        std::min_element(inside.begin(), inside.end(), [](auto& a, auto& b) { return a.second < b.second; });
    const auto farthest =
        std::max_element(inside.begin(), inside.end(), [](auto& a, auto& b) { return a.second < b.second; });
    EXPECT_GT(v.image.pixel(nearest->first.first, nearest->first.second).r,
              v.image.pixel(farthest->first.first, farthest->first.second).r + 0.3f);
}

TEST(Wireframe, MarksThePixelsOnTheTrianglesEdges) {
    const scenes::Scene s = scene_of(facing_plane(2.4, 2, 0, 0, 0, -70));
    const scenes::ViewImage v = view_of(s, View::wireframe);
    const Projection pr = projection_of(s, 0);
    const std::vector<scenes::SceneDraw> draws = scenes::scene_draws(s, {}, s.width, s.height);
    const Mesh& mesh = *draws[0].mesh;
    std::vector<std::pair<glm::dvec2, glm::dvec2>> edges;
    for (std::size_t t = 0; t < mesh.triangle_count(); ++t)
        for (std::size_t k = 0; k < 3; ++k)
            edges.emplace_back(
                glm::dvec2(pr.window(double3(mesh.positions[index_of(mesh, 3 * t + k)]))),
                glm::dvec2(pr.window(double3(mesh.positions[index_of(mesh, 3 * t + (k + 1) % 3)]))));
    auto distance = [&](glm::dvec2 p) {
        double d = INFINITY;
        for (const auto& [a, b] : edges) d = std::min(d, segment_distance(p, a, b));
        return d;
    };
    const float3 edge(1.0f, 0.85f, 0.1f), covered(0.15f);
    int marked = 0, plain = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const float4 px = v.image.pixel(x, y);
            const double d = distance({x + 0.5, y + 0.5});
            // A marked pixel's centre and its neighbour's lie on the two sides of an edge.
            if (same(px, edge)) {
                ++marked;
                EXPECT_LT(d, 1.0 + 1e-6) << x << "," << y;
            }
            plain += same(px, covered);
        }
    EXPECT_GT(marked, 100);
    EXPECT_GT(plain, 500);
    // Every edge has marked pixels all along it.
    for (const auto& [a, b] : edges)
        for (double t = 0.02; t < 1; t += 0.02) {
            const glm::dvec2 p = a + t * (b - a);
            bool found = false;
            for (int y = int(p.y) - 1; y <= int(p.y) + 1; ++y)
                for (int x = int(p.x) - 1; x <= int(p.x) + 1; ++x)
                    found = found || (x >= 0 && y >= 0 && x < s.width && y < s.height &&
                                      same(v.image.pixel(x, y), edge));
            EXPECT_TRUE(found) << "no edge pixel near (" << p.x << ", " << p.y << ")";
        }
}

TEST(Culled, AMirroredObjectLosesOnlyItsBackFaces) {
    const std::string sphere = R"({ "name": "mirrored", "mesh": { "type": "uv_sphere", "segments": [24, 12] },
        "transform": { "scale": [-1, 1, 1] } })";
    const float3 kept(0.6f), culled(0.9f, 0.15f, 0.1f);
    auto count = [](const scenes::ViewImage& v, const float3& c) {
        int n = 0;
        for (int y = 0; y < v.image.height(); ++y)
            for (int x = 0; x < v.image.width(); ++x) n += same(v.image.pixel(x, y), c);
        return n;
    };
    // The mirror reverses the winding and the cull mode with it: the outside is kept, nothing culled shows.
    const scenes::ViewImage back = view_of(scene_of(sphere, "back"), View::culled);
    EXPECT_GT(count(back, kept), 300);
    EXPECT_EQ(count(back, culled), 0);
    // Culling the front faces instead: the near half is culled and in front of the kept far half.
    const scenes::ViewImage front = view_of(scene_of(sphere, "front"), View::culled);
    EXPECT_EQ(count(front, kept), 0);
    EXPECT_GT(count(front, culled), count(back, kept) * 95 / 100);
    // A square seen from behind is all culled.
    const scenes::ViewImage behind = view_of(scene_of(facing_plane(2, 1, 0, 0, 0, 90), "back"), View::culled);
    EXPECT_GT(count(behind, culled), 500);
    EXPECT_EQ(count(behind, kept), 0);
}

TEST(Clipped, ShowsTheTrianglesThatCrossTheNearPlane) {
    // A floor that runs from behind the camera to far in front: the near plane cuts its first rows.
    const scenes::Scene s =
        scene_of(R"({ "name": "floor", "mesh": { "type": "plane", "size": 40, "segments": 20 },
        "transform": { "translate": [0.3, -1, 10] } })");
    const scenes::ViewImage v = view_of(s, View::clipped);
    const Projection pr = projection_of(s, 0);
    const std::vector<scenes::SceneDraw> draws = scenes::scene_draws(s, {}, s.width, s.height);
    const Mesh& mesh = *draws[0].mesh;
    const float3 kept(0.6f), clipped(1.0f, 0.55f, 0.1f);
    int seen[2] = {0, 0};
    for (int y = s.height / 2 + 1; y < s.height; ++y)  // the floor is below the horizon
        for (int x = 0; x < s.width; ++x) {
            const double3 p = pr.on_plane(x + 0.5, y + 0.5);
            for (std::size_t t = 0; t < mesh.triangle_count(); ++t) {
                glm::dvec2 c[3];
                std::uint32_t any = 0, all = ~0u;
                for (int k = 0; k < 3; ++k) {
                    const double3 q(mesh.positions[index_of(mesh, 3 * t + k)]);
                    c[k] = {q.x, q.z};
                    const double4 h = pr.clip(q);
                    const std::uint32_t code =
                        (h.w < 1e-30 ? 1u : 0u) | (h.z < 0 ? 2u : 0u) | (h.z > h.w ? 4u : 0u);
                    any |= code, all &= code;
                }
                const glm::dvec2 q(p.x, p.z);
                double inside = INFINITY;
                for (int k = 0; k < 3; ++k)
                    inside =
                        std::min(inside, side(c[k], c[(k + 1) % 3], q) / glm::length(c[(k + 1) % 3] - c[k]) *
                                             (side(c[0], c[1], c[2]) > 0 ? 1 : -1));
                if (inside < 0.05) continue;  // not this triangle, or too near its edge to say
                const bool cut = any != 0 && all == 0;
                ++seen[cut];
                EXPECT_TRUE(same(v.image.pixel(x, y), cut ? clipped : kept))
                    << x << "," << y << " triangle " << t;
            }
        }
    EXPECT_GT(seen[0], 100);
    EXPECT_GT(seen[1], 100);
}

TEST(Triangles, CoverWhatTheRenderCoversATriangleAColour) {
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_three_programs.json");
    scenes::RenderOptions o;
    o.format = ColorFormat::rgba32f, o.threads = 2;
    const RenderTarget render = scenes::render_scene(s, o).target;
    const scenes::ViewImage v = scenes::render_view(s, o, View::triangles);
    std::set<std::array<float, 3>> colours;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            const bool drawn = render.depth()[std::size_t(y) * s.width + x] != 1.0f;
            const float4 p = v.image.pixel(x, y);
            EXPECT_EQ(drawn, !same(p, float3(0))) << x << "," << y;
            if (drawn) colours.insert({p.r, p.g, p.b});
        }
    EXPECT_GT(colours.size(), 1000u);  // the front halves of three 64 x 32 spheres
    // Two triangles, two colours, each flat.
    const scenes::ViewImage square = view_of(scene_of(facing_plane(2, 1, 0, 0, 0)), View::triangles);
    colours.clear();
    for (int y = 0; y < square.image.height(); ++y)
        for (int x = 0; x < square.image.width(); ++x)
            if (const float4 p = square.image.pixel(x, y); !same(p, float3(0)))
                colours.insert({p.r, p.g, p.b});
    EXPECT_EQ(colours.size(), 2u);
}

TEST(Normals, AreTheNormalsTheProgramObserves) {
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_nonuniform_sphere.json");
    scenes::RenderOptions o;
    o.format = ColorFormat::rgba32f, o.threads = 2, o.program = "normals";
    const RenderTarget by_program = scenes::render_scene(s, o).target;
    // lambert_wit's N is the normals program's N: the same image, to the bit.
    auto differing = [&](const RenderTarget& a) {
        int n = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x)
                n += !same(a.pixel(x, y), float3(by_program.pixel(x, y))) &&
                     by_program.depth()[std::size_t(y) * s.width + x] != 1.0f;
        return n;
    };
    EXPECT_EQ(differing(view_of(s, View::normals, "lambert_wit").image), 0);
    // lambert_world's (normal times World) is not, on this non-uniformly scaled sphere.
    EXPECT_GT(differing(view_of(s, View::normals, "lambert_world").image), 1000);
}

TEST(NdotL, IsTheCosineTheProgramObserves) {
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_nonuniform_sphere.json");
    scenes::RenderOptions o;
    o.format = ColorFormat::rgba32f, o.threads = 2, o.program = "ndotl_colour";
    const RenderTarget expected = scenes::render_scene(s, o).target;
    for (const char* program : {"lambert_wit", "half_lambert"}) {
        const scenes::ViewImage v = view_of(s, View::ndotl, program);
        int differing = 0, blue = 0;
        for (int y = 0; y < s.height; ++y)
            for (int x = 0; x < s.width; ++x) {
                if (expected.depth()[std::size_t(y) * s.width + x] == 1.0f) continue;
                const float4 p = v.image.pixel(x, y);
                differing += !same(p, float3(expected.pixel(x, y)));
                blue += p.b > 0 && p.r == 0;
            }
        EXPECT_EQ(differing, 0) << program;
        EXPECT_GT(blue, 100) << program << ": the sphere's unlit side";
    }
}

TEST(Value, IsAnyValueTheProgramObserves) {
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_nonuniform_sphere.json");
    scenes::RenderOptions o;
    o.format = ColorFormat::rgba32f, o.threads = 2, o.program = "lambert_wit";
    const RenderTarget render = scenes::render_scene(s, o).target;
    // The colour before saturate, saturated as a view's colours are, is the program's COLOR0.
    const scenes::ViewImage vector = scenes::render_view(s, o, View::value, "colour before saturate");
    const RenderTarget& colour = vector.image;
    EXPECT_FALSE(vector.scale);  // drawn as RGB: no ramp stands for it
    EXPECT_TRUE(scenes::render_view(s, o, View::value, "N.L").scale);
    int covered = 0;
    for (int y = 0; y < s.height; ++y)
        for (int x = 0; x < s.width; ++x) {
            if (render.depth()[std::size_t(y) * s.width + x] == 1.0f) continue;
            ++covered;
            EXPECT_TRUE(same(colour.pixel(x, y), float3(render.pixel(x, y)))) << x << "," << y;
        }
    EXPECT_GT(covered, 5000);
    EXPECT_THROW(scenes::render_view(s, o, View::value, "d * d"), scenes::SceneError);  // Half-Lambert's
    EXPECT_EQ(scenes::parse_view("value:d * d"), View::value);
    EXPECT_EQ(scenes::value_name("value:d * d"), "d * d");
    EXPECT_FALSE(scenes::parse_view("value:"));
}

TEST(NdotL, NamesTheProgramThatObservesNone) {
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_nonuniform_sphere.json");
    try {
        view_of(s, View::ndotl, "ambient_emissive");
        ADD_FAILURE() << "ambient_emissive observes no N.L";
    } catch (const scenes::SceneError& e) {
        EXPECT_NE(std::string(e.what()).find("ambient_emissive"), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("\"colour before saturate\""), std::string::npos) << e.what();
        EXPECT_NE(std::string(e.what()).find("\"N.L\""), std::string::npos) << e.what();
    }
}

TEST(GwitError, IsTheAngleBetweenTheTwoNormals) {
    const scenes::Scene s = scenes::load_scene(source_dir() / "scenes/lesson_nonuniform_sphere.json");
    const scenes::ViewImage v = view_of(s, View::gwit_error);
    ASSERT_TRUE(v.scale);
    const std::vector<scenes::SceneDraw> draws = scenes::scene_draws(s, {}, s.width, s.height);
    const ObjectState& st = draws[0].state;
    const glm::dmat3 world(st.world), wit = glm::inverseTranspose(world);
    double most = 0;
    for (const float3& n : draws[0].mesh->normals) {
        const double3 a = glm::normalize(world * double3(n)), b = glm::normalize(wit * double3(n));
        most = std::max(most, std::acos(std::min(1.0, glm::dot(a, b))) * 180 / 3.141592653589793);
    }
    EXPECT_NEAR(v.scale->high, most, 1e-6);
    EXPECT_GT(most, 20);
    // A uniform scale and a rotation: the two normals agree everywhere, the view is black.
    const scenes::ViewImage uniform =
        view_of(scene_of(R"({ "name": "ball", "mesh": { "type": "uv_sphere", "segments": [16, 8] },
                   "transform": { "scale": [2, 2, 2], "rotate": { "axis": [1, 2, 3], "degrees": 40 } } })"),
                View::gwit_error);
    EXPECT_LT(uniform.scale->high, 1e-5);
}

TEST(ViewCommand, WritesTheViewWithItsLegendAndRefusesWhatItCannotShow) {
    const std::string out = (output_dir() / "view_depth.png").string();
    const std::string scene = (source_dir() / "scenes/lesson_nonuniform_sphere.json").string();
    const CliRun ok = run_softvs("render " + scene + " --view depth --size 160x90 -o " + out, "view", true);
    ASSERT_EQ(ok.exit_code, 0) << ok.err;
    const ImageFile image = read_image(out);
    EXPECT_EQ(image.width, 160);
    EXPECT_EQ(image.height, 90 + 36);  // the legend strip
    const CliRun overlay =
        run_softvs("render " + scene + " --wireframe-overlay --size 160x90 -o " + out, "view", true);
    EXPECT_EQ(overlay.exit_code, 0) << overlay.err;
    for (const std::string& args :
         {std::string("--view sideways"), std::string("--view depth --depth-out d.exr"),
          std::string("--view normals --samples 4")}) {
        const CliRun bad = run_softvs("render " + scene + " " + args + " -o " + out, "view");
        EXPECT_EQ(bad.exit_code, 2) << args;
        EXPECT_NE(bad.err.find("--view"), std::string::npos) << args << ": " << bad.err;
    }
}

TEST(CompareCommand, PastesEachRenderAndItsDifferenceUnderTheirLabels) {
    const std::string out = (output_dir() / "compare_sheet.png").string();
    const std::string scene = (source_dir() / "scenes/lesson_nonuniform_sphere.json").string();
    const CliRun run = run_softvs(
        "compare " + scene + " --programs lambert_world,lambert_wit --size 64x36 --gain 8 -o " + out,
        "compare", true);
    ASSERT_EQ(run.exit_code, 0) << run.err;
    const ImageFile sheet = read_image(out);
    const int w = 64, h = 36, columns = compare::sheet_columns(2);
    EXPECT_EQ(columns, 3);  // two panels and one difference
    EXPECT_EQ(sheet.width, compare::kGap + columns * (w + compare::kGap));
    EXPECT_EQ(sheet.height, compare::kGap + h + compare::kLabelHeight + compare::kGap);
    auto byte = [&](int x, int y, int c) {
        return int(std::lround(sheet.pixels[(std::size_t(y) * sheet.width + x) * sheet.channels + c] * 255));
    };
    const scenes::Scene s = scenes::load_scene(scene);
    RenderTarget renders[2] = {RenderTarget(1, 1, ColorFormat::rgba8),
                               RenderTarget(1, 1, ColorFormat::rgba8)};
    for (int k = 0; k < 2; ++k) {
        scenes::RenderOptions o;
        o.width = w, o.height = h, o.threads = 2, o.program = k == 0 ? "lambert_world" : "lambert_wit";
        o.format = ColorFormat::rgba32f;
        renders[k] = scenes::render_scene(s, o).target;
    }
    int mismatched = 0, differing = 0;
    for (int y = 0; y < h; ++y)
        for (int x = 0; x < w; ++x)
            for (int c = 0; c < 3; ++c) {
                const float a = renders[0].pixel(x, y)[c], b = renders[1].pixel(x, y)[c];
                for (int k = 0; k < 2; ++k) {  // the panels: each render as its 8-bit image has it
                    const auto [x0, y0] = compare::cell_origin(k, columns, w, h);
                    mismatched += byte(x0 + x, y0 + y, c) != to_unorm8(k == 0 ? a : b);
                }
                const auto [x2, y2] = compare::cell_origin(2, columns, w, h);  // |b - a| * 8
                mismatched += byte(x2 + x, y2 + y, c) != to_unorm8(std::abs(b - a) * 8.0f);
                differing += a != b;
            }
    EXPECT_EQ(mismatched, 0);
    EXPECT_GT(differing, 100);  // lambert_world is wrong on this sphere
    // Each label has ink under its cell.
    for (int k = 0; k < 3; ++k) {
        const auto [x0, y0] = compare::cell_origin(k, columns, w, h);
        int ink = 0;
        for (int y = y0 + h; y < y0 + h + compare::kLabelHeight; ++y)
            for (int x = x0; x < x0 + w; ++x) ink += byte(x, y, 0) > 128;
        EXPECT_GT(ink, 10) << "cell " << k;
    }
    for (const std::string& args :
         {std::string("--programs nosuch"), std::string("--knobs samples=3"), std::string("--knobs bogus=1"),
          std::string("--knobs subpixel-bits"),
          std::string("--knobs ") +
              std::string("samples=1,samples=4,samples=16,samples=64,edges=fixed,edges=float,"
                          "subpixel-bits=4,subpixel-bits=8,subpixel-bits=12,subpixel-bits=16,"
                          "interpolation=affine,interpolation=perspective,shading=vertex,"
                          "shading=pixel,depth=forward,depth=reversed,arithmetic=double")}) {
        const CliRun bad = run_softvs("compare " + scene + " " + args + " -o " + out, "compare");
        EXPECT_EQ(bad.exit_code, 2) << args;
        EXPECT_NE(bad.err.find(args.substr(0, args.find(' '))), std::string::npos) << args << ": " << bad.err;
    }
}

}  // namespace
}  // namespace softvs::test
