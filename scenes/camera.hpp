// camera.hpp — cameras: a view matrix and a projection, from a look-at, a glTF camera node, or
// framed automatically around what will be drawn.
#pragma once

#include <limits>
#include <string>

#include "rasterizer/hlsl.hpp"

namespace softvs::scenes {

struct Camera {
    std::string name;
    hlsl::double4x4 view{1.0};   // world -> view
    hlsl::double3 eye{0, 0, 0};  // its position in world space
    bool right_handed = true;    // the view space looks along -z (right) or +z (left)
    bool orthographic = false;
    double fov_y = 1.0471975511965976;  // perspective: vertical field of view, radians (60 degrees)
    double x_mag = 1, y_mag = 1;        // orthographic: half the view's width and height
    double z_near = 0.1;
    double z_far = 100;  // may be +infinity for a perspective camera (glTF without zfar)
};

// A camera at `eye` looking at `target` (D3DXMatrixLookAtLH/RH), perspective.
Camera look_at_camera(const std::string& name, hlsl::double3 eye, hlsl::double3 target, hlsl::double3 up,
                      double fov_y, double z_near, double z_far, bool right_handed);

// The projection for an image of the given aspect (width / height). Perspective: D3DXMatrixPerspectiveFov
// (or its infinite-far limit); orthographic: D3DXMatrixOrtho with width 2*x_mag, height 2*y_mag.
// Clip z in [0, 1] either way.
hlsl::double4x4 projection(const Camera& c, double aspect);

struct Bounds {
    hlsl::double3 min{std::numeric_limits<double>::infinity()};
    hlsl::double3 max{-std::numeric_limits<double>::infinity()};
    bool empty() const { return !(min.x <= max.x); }
    void add(const hlsl::double3& p) { min = glm::min(min, p), max = glm::max(max, p); }
    void add(const Bounds& b) {
        if (!b.empty()) add(b.min), add(b.max);
    }
};

// The default view direction of the automatic camera: from the front (+Z, glTF's "forward" of a
// model), a little to the right and above.
inline constexpr hlsl::double3 kAutoCameraFrom{0.5, 0.35, 1.0};

// A right-handed perspective camera (45 degree vertical fov) that looks at the centre of `b` from
// direction `from`, far enough for the bounding sphere to fit in both the width and the height of an
// image of the given aspect, with near and far planes hugging the sphere.
Camera auto_camera(const Bounds& b, hlsl::double3 from, double aspect);

}  // namespace softvs::scenes
