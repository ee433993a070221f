#include "scene.hpp"

#include <cmath>
#include <fstream>
#include <initializer_list>
#include <numbers>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "procedural.hpp"
#include "vertex_programs/registry.hpp"

namespace softvs::scenes {
namespace {

using hlsl::double3;
using hlsl::double4;
using hlsl::double4x4;
using nlohmann::json;

// A JSON value together with where it is: every error names the file and the key path.
class Node {
  public:
    Node(const json& j, std::string path, const std::string& file)
        : j_(j), path_(std::move(path)), file_(file) {}

    [[noreturn]] void fail(const std::string& what) const {
        throw SceneError(file_ + ": " + (path_.empty() ? "(top level)" : path_) + ": " + what);
    }
    const std::string& path() const { return path_; }

    bool has(const char* key) const { return j_.contains(key); }
    Node at(const char* key) const {
        if (!j_.contains(key)) fail(std::string("missing required key \"") + key + "\"");
        return child(key);
    }
    std::optional<Node> get(const char* key) const {
        if (!j_.contains(key)) return std::nullopt;
        return child(key);
    }
    // Unknown keys are errors, not silently ignored: a typo ("difuse") must not pass unnoticed.
    void allow_only(std::initializer_list<const char*> keys) const {
        object();
        for (auto it = j_.begin(); it != j_.end(); ++it) {
            bool known = false;
            for (const char* k : keys) known = known || it.key() == k;
            if (!known) {
                std::string list;
                for (const char* k : keys) list += (list.empty() ? "" : ", ") + std::string(k);
                Node(it.value(), join(it.key()), file_).fail("unknown key; expected one of: " + list);
            }
        }
    }
    void object() const {
        if (!j_.is_object()) fail("expected an object, got " + std::string(j_.type_name()));
    }
    std::size_t array(std::size_t min_size, std::size_t max_size) const {
        if (!j_.is_array()) fail("expected an array, got " + std::string(j_.type_name()));
        if (j_.size() < min_size || j_.size() > max_size)
            fail("expected " +
                 (min_size == max_size ? std::to_string(min_size)
                                       : std::to_string(min_size) + " to " + std::to_string(max_size)) +
                 " elements, got " + std::to_string(j_.size()));
        return j_.size();
    }
    Node element(std::size_t i) const { return Node(j_[i], path_ + "[" + std::to_string(i) + "]", file_); }

    double number() const {
        if (!j_.is_number()) fail("expected a number, got " + std::string(j_.type_name()));
        const double v = j_.get<double>();
        if (!std::isfinite(v)) fail("expected a finite number");
        return v;
    }
    double number_in(double lo, double hi, const char* what) const {
        const double v = number();
        if (!(v >= lo && v <= hi)) fail("expected " + std::string(what) + ", got " + j_.dump());
        return v;
    }
    int integer(int lo, int hi) const {
        if (!j_.is_number_integer())
            fail("expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                 j_.dump());
        const long long v = j_.get<long long>();
        if (v < lo || v > hi)
            fail("expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi) + ", got " +
                 j_.dump());
        return int(v);
    }
    std::string string() const {
        if (!j_.is_string()) fail("expected a string, got " + std::string(j_.type_name()));
        return j_.get<std::string>();
    }
    std::string one_of(std::initializer_list<const char*> options) const {
        const std::string s = string();
        std::string list;
        for (const char* o : options) {
            if (s == o) return s;
            list += (list.empty() ? "" : ", ") + std::string("\"") + o + "\"";
        }
        fail("expected one of " + list + ", got \"" + s + "\"");
    }
    double3 vec3() const {
        array(3, 3);
        return {element(0).number(), element(1).number(), element(2).number()};
    }
    double3 colour() const {  // RGB, each >= 0 (values above 1 are allowed: saturate happens later)
        const double3 c = vec3();
        for (int i = 0; i < 3; ++i)
            if (c[i] < 0) element(std::size_t(i)).fail("expected a colour component >= 0");
        return c;
    }

  private:
    Node child(const char* key) const { return Node(j_.at(key), join(key), file_); }
    std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

    const json& j_;
    std::string path_;
    const std::string& file_;
};

constexpr double kDegrees = std::numbers::pi / 180.0;

std::shared_ptr<const Mesh> read_mesh(const Node& n) {
    n.object();
    const std::string type = n.at("type").one_of({"uv_sphere", "torus", "cube", "plane"});
    auto segments = [&](int default_u, int default_v, int min_v) {
        if (!n.has("segments")) return std::pair{default_u, default_v};
        const Node s = n.at("segments");
        s.array(2, 2);
        return std::pair{s.element(0).integer(3, 1 << 14), s.element(1).integer(min_v, 1 << 14)};
    };
    if (type == "uv_sphere") {
        n.allow_only({"type", "segments"});
        const auto [u, v] = segments(64, 32, 2);
        return std::make_shared<Mesh>(make_uv_sphere(u, v));
    }
    if (type == "torus") {
        n.allow_only({"type", "segments", "major_radius", "minor_radius"});
        const auto [u, v] = segments(64, 32, 3);
        const double R =
            n.has("major_radius") ? n.at("major_radius").number_in(1e-30, 1e30, "a radius > 0") : 1.0;
        const double r =
            n.has("minor_radius") ? n.at("minor_radius").number_in(1e-30, 1e30, "a radius > 0") : 0.35;
        return std::make_shared<Mesh>(make_torus(u, v, R, r));
    }
    if (type == "cube") {
        n.allow_only({"type", "size"});
        return std::make_shared<Mesh>(
            make_cube(n.has("size") ? n.at("size").number_in(1e-30, 1e30, "a size > 0") : 1.0));
    }
    n.allow_only({"type", "size", "segments"});
    const double size = n.has("size") ? n.at("size").number_in(1e-30, 1e30, "a size > 0") : 1.0;
    const int k = n.has("segments") ? n.at("segments").integer(1, 1 << 12) : 1;
    return std::make_shared<Mesh>(make_plane(size, k));
}

// World = scale, then rotate, then translate (HLSL order S * R * T; glm T * R * S), or a matrix.
double4x4 read_transform(const Node& n) {
    n.allow_only({"scale", "rotate", "translate", "matrix"});
    if (n.has("matrix")) {
        if (n.has("scale") || n.has("rotate") || n.has("translate"))
            n.fail("\"matrix\" replaces scale/rotate/translate; give one or the other");
        const Node m = n.at("matrix");
        m.array(4, 4);
        hlsl::double4 rows[4];
        for (std::size_t r = 0; r < 4; ++r) {
            const Node row = m.element(r);
            row.array(4, 4);
            for (std::size_t c = 0; c < 4; ++c) rows[r][int(c)] = row.element(c).number();
        }
        return hlsl::detail::from_rows(rows[0], rows[1], rows[2], rows[3]);
    }
    double4x4 world(1.0);
    if (auto s = n.get("scale")) {
        const double3 v = s->vec3();
        world = hlsl::mul(world, hlsl::scaling(v.x, v.y, v.z));
    }
    if (auto r = n.get("rotate")) {
        r->allow_only({"axis", "degrees"});
        const double3 axis = r->at("axis").vec3();
        if (!(glm::dot(axis, axis) > 0)) r->at("axis").fail("the rotation axis has zero length");
        world = hlsl::mul(world, hlsl::rotation_axis(axis, r->at("degrees").number() * kDegrees));
    }
    if (auto t = n.get("translate")) {
        const double3 v = t->vec3();
        world = hlsl::mul(world, hlsl::translation(v.x, v.y, v.z));
    }
    return world;
}

Material read_material(const Node& n) {
    n.allow_only({"ambient", "diffuse", "emissive"});
    Material m;
    if (auto a = n.get("ambient")) m.ambient = a->colour();
    if (auto d = n.get("diffuse")) m.diffuse = d->colour();
    if (auto e = n.get("emissive")) m.emissive = e->colour();
    return m;
}

}  // namespace

Scene parse_scene(const std::string& text, const std::string& source) {
    json root;
    try {
        root = json::parse(text);
    } catch (const json::parse_error& e) {
        // nlohmann's message already says "at line L, column C".
        throw SceneError(source + ": not valid JSON: " + e.what());
    }
    Scene s;
    s.source = source;
    const Node top(root, "", source);
    top.allow_only({"image", "camera", "light", "cull", "objects", "comment"});

    if (auto img = top.get("image")) {
        img->allow_only({"width", "height", "background"});
        if (auto w = img->get("width")) s.width = w->integer(1, RenderTarget::kMaxSide);
        if (auto h = img->get("height")) s.height = h->integer(1, RenderTarget::kMaxSide);
        if (auto b = img->get("background")) {
            const std::size_t n = b->array(3, 4);  // RGB or RGBA; alpha defaults to 1
            for (std::size_t i = 0; i < n; ++i) s.background[int(i)] = b->element(i).number();
        }
    }
    if (auto cam = top.get("camera")) {
        cam->allow_only({"eye", "target", "up", "fov_y_degrees", "near", "far", "handedness"});
        if (auto v = cam->get("eye")) s.camera.eye = v->vec3();
        if (auto v = cam->get("target")) s.camera.target = v->vec3();
        if (auto v = cam->get("up")) s.camera.up = v->vec3();
        if (auto v = cam->get("fov_y_degrees"))
            s.camera.fov_y_degrees = v->number_in(1e-3, 179.999, "degrees in (0, 180)");
        if (auto v = cam->get("near")) s.camera.z_near = v->number_in(1e-30, 1e30, "a distance > 0");
        if (auto v = cam->get("far")) s.camera.z_far = v->number_in(1e-30, 1e30, "a distance > 0");
        if (auto v = cam->get("handedness")) s.camera.right_handed = v->one_of({"right", "left"}) == "right";
        if (!(s.camera.z_far > s.camera.z_near)) cam->fail("\"far\" must be greater than \"near\"");
        const double3 view = s.camera.target - s.camera.eye;
        if (!(glm::dot(view, view) > 0)) cam->fail("\"eye\" and \"target\" are the same point");
        const double3 side = glm::cross(s.camera.up, view);
        if (!(glm::dot(side, side) > 0)) cam->fail("\"up\" is zero or parallel to the view direction");
    }
    if (auto light = top.get("light")) {
        light->allow_only({"direction", "diffuse", "ambient"});
        if (auto d = light->get("direction")) {
            const double3 v = d->vec3();
            const double len = std::sqrt(glm::dot(v, v));
            if (!(len > 0) || !std::isfinite(len))
                d->fail("the light direction must have a non-zero, finite length");
            s.light.direction = v / len;
        }
        if (auto c = light->get("diffuse")) s.light.diffuse = c->colour();
        if (auto c = light->get("ambient")) s.light.ambient = c->colour();
    }
    if (auto c = top.get("cull")) {
        const std::string v = c->one_of({"back", "front", "none"});
        s.cull = v == "back" ? Cull::back : v == "front" ? Cull::front : Cull::none;
    }

    const Node objects = top.at("objects");
    const std::size_t count = objects.array(1, 1 << 16);
    for (std::size_t i = 0; i < count; ++i) {
        const Node o = objects.element(i);
        o.allow_only({"name", "mesh", "transform", "material", "program"});
        Object obj;
        obj.name = o.has("name") ? o.at("name").string() : "object " + std::to_string(i);
        obj.mesh = read_mesh(o.at("mesh"));
        if (auto t = o.get("transform")) obj.world = read_transform(*t);
        if (auto m = o.get("material")) obj.material = read_material(*m);
        obj.program = o.has("program") ? o.at("program").string() : "lambert_wit";
        if (!programs::find(obj.program))
            o.at("program").fail("unknown program \"" + obj.program + "\"; known: " + programs::names());
        s.objects.push_back(std::move(obj));
    }
    return s;
}

Scene load_scene(const std::filesystem::path& file) {
    std::ifstream in(file, std::ios::binary);
    if (!in) throw SceneError(file.string() + ": cannot open the scene file");
    std::ostringstream text;
    text << in.rdbuf();
    if (in.bad()) throw SceneError(file.string() + ": cannot read the scene file");
    return parse_scene(text.str(), file.string());
}

}  // namespace softvs::scenes
