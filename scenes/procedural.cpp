#include "procedural.hpp"

#include <cmath>
#include <numbers>

namespace softvs::scenes {
namespace {

using hlsl::double3;

struct Builder {
    Mesh mesh;
    std::vector<std::uint32_t> indices;
    void vertex(double3 p, double3 n) {
        n = n / std::sqrt(glm::dot(n, n));
        mesh.positions.emplace_back(p);
        mesh.normals.emplace_back(n);
    }
    void triangle(std::uint32_t a, std::uint32_t b, std::uint32_t c) {
        indices.insert(indices.end(), {a, b, c});
    }
    Mesh finish() {
        mesh.indices = std::move(indices);
        return std::move(mesh);
    }
};

}  // namespace

Mesh make_uv_sphere(int u, int v) {
    Builder m;
    const double pi = std::numbers::pi;
    for (int j = 0; j <= v; ++j)
        for (int i = 0; i < u; ++i) {
            const double th = pi * j / v, ph = 2 * pi * i / u;
            // The poles are exact: sin(pi) is not 0 in floating point, so say it.
            const double s = (j == 0 || j == v) ? 0.0 : std::sin(th), c = (j == v) ? -1.0 : std::cos(th);
            const double3 p(s * std::cos(ph), c, s * std::sin(ph));
            m.vertex(p, p);
        }
    for (int j = 0; j < v; ++j)
        for (int i = 0; i < u; ++i) {
            const std::uint32_t a = j * u + i, b = j * u + (i + 1) % u, c = a + u, d = b + u;
            if (j != 0) m.triangle(a, b, c);      // no degenerate triangle at the north pole
            if (j != v - 1) m.triangle(b, d, c);  // ... nor at the south pole
        }
    return m.finish();
}

Mesh make_torus(int u, int v, double major_radius, double minor_radius) {
    Builder m;
    const double pi = std::numbers::pi, R = major_radius, r = minor_radius;
    for (int j = 0; j < v; ++j)
        for (int i = 0; i < u; ++i) {
            const double ph = 2 * pi * i / u, ps = 2 * pi * j / v;
            const double3 n(std::cos(ps) * std::cos(ph), std::sin(ps), std::cos(ps) * std::sin(ph));
            m.vertex(double3((R + r * std::cos(ps)) * std::cos(ph), r * std::sin(ps),
                             (R + r * std::cos(ps)) * std::sin(ph)),
                     n);
        }
    for (int j = 0; j < v; ++j)
        for (int i = 0; i < u; ++i) {
            const std::uint32_t a = j * u + i, b = j * u + (i + 1) % u, c = ((j + 1) % v) * u + i,
                                d = ((j + 1) % v) * u + (i + 1) % u;
            m.triangle(a, c, b);
            m.triangle(b, c, d);
        }
    return m.finish();
}

Mesh make_cube(double size) {
    Builder m;
    const double h = size / 2;
    // Each face: its normal n and two in-plane axes s, t with s x t = n, so corners in the order
    // (-s-t, +s-t, +s+t, -s+t) are counter-clockwise seen from outside.
    const double3 faces[6][3] = {{{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, {{-1, 0, 0}, {0, 0, 1}, {0, 1, 0}},
                                 {{0, 1, 0}, {0, 0, 1}, {1, 0, 0}}, {{0, -1, 0}, {1, 0, 0}, {0, 0, 1}},
                                 {{0, 0, 1}, {1, 0, 0}, {0, 1, 0}}, {{0, 0, -1}, {0, 1, 0}, {1, 0, 0}}};
    for (const auto& f : faces) {
        const double3 n = f[0], s = f[1], t = f[2];
        const auto base = std::uint32_t(m.mesh.positions.size());
        for (const auto& [a, b] : {std::pair{-1.0, -1.0}, {1.0, -1.0}, {1.0, 1.0}, {-1.0, 1.0}})
            m.vertex((n + a * s + b * t) * h, n);
        m.triangle(base, base + 1, base + 2);
        m.triangle(base, base + 2, base + 3);
    }
    return m.finish();
}

Mesh make_plane(double size, int n) {
    Builder m;
    for (int j = 0; j <= n; ++j)
        for (int i = 0; i <= n; ++i)
            m.vertex({size * (double(i) / n - 0.5), 0.0, size * (double(j) / n - 0.5)}, {0, 1, 0});
    // Seen from +Y, with x to the right, +z points toward the viewer's bottom: (i,j) -> (i,j+1)
    // -> (i+1,j) is counter-clockwise seen from above (cross product +Y).
    for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
            const std::uint32_t a = j * (n + 1) + i, b = a + 1, c = a + (n + 1), d = c + 1;
            m.triangle(a, c, b);
            m.triangle(b, c, d);
        }
    return m.finish();
}

Mesh make_fill_quads(int layers, double distance, double fov_y, double aspect, bool back_to_front) {
    Builder m;
    const double tan_half = std::tan(fov_y / 2);
    for (int k = 0; k < layers; ++k) {
        const double z = 0.1 * k, hh = 0.95 * (distance + z) * tan_half, hw = hh * aspect;
        // Counter-clockwise seen from -Z, where the camera is: the quads face it.
        for (const auto& [x, y] : {std::pair{1.0, -1.0}, {-1.0, -1.0}, {-1.0, 1.0}, {1.0, 1.0}})
            m.vertex({x * hw, y * hh, z}, {0.5 * x, 0.5 * y, -1.0});
    }
    for (int n = 0; n < layers; ++n) {
        const auto b = std::uint32_t(4 * (back_to_front ? layers - 1 - n : n));
        m.triangle(b, b + 1, b + 2);
        m.triangle(b, b + 2, b + 3);
    }
    return m.finish();
}

}  // namespace softvs::scenes
