#include "camera.hpp"

#include <algorithm>
#include <cmath>

namespace softvs::scenes {

Camera look_at_camera(const std::string& name, hlsl::double3 eye, hlsl::double3 target, hlsl::double3 up,
                      double fov_y, double z_near, double z_far, bool right_handed) {
    Camera c;
    c.name = name;
    c.view = hlsl::look_at(eye, target, up, right_handed);
    c.eye = eye;
    c.right_handed = right_handed;
    c.fov_y = fov_y;
    c.z_near = z_near;
    c.z_far = z_far;
    return c;
}

hlsl::double4x4 projection(const Camera& c, double aspect) {
    const double zn = c.z_near, zf = c.z_far;
    if (c.orthographic) {
        // D3DXMatrixOrthoLH/RH: z' = z / (zf - zn) - zn / (zf - zn) (LH), with the sign of z flipped for RH.
        const double q = 1.0 / (zf - zn), s = c.right_handed ? -1.0 : 1.0;
        return hlsl::detail::from_rows({1.0 / c.x_mag, 0, 0, 0}, {0, 1.0 / c.y_mag, 0, 0}, {0, 0, s * q, 0},
                                       {0, 0, -zn * q, 1});
    }
    if (std::isinf(zf)) {
        // The zf -> infinity limit of D3DXMatrixPerspectiveFov: z_clip / w = 1 - zn / depth.
        const double y_scale = 1.0 / std::tan(c.fov_y / 2), x_scale = y_scale / aspect,
                     s = c.right_handed ? -1.0 : 1.0;
        return hlsl::detail::from_rows({x_scale, 0, 0, 0}, {0, y_scale, 0, 0}, {0, 0, s, s}, {0, 0, -zn, 0});
    }
    return hlsl::perspective_fov(c.fov_y, aspect, zn, zf, c.right_handed);
}

Camera auto_camera(const Bounds& b, hlsl::double3 from, double aspect) {
    const hlsl::double3 centre = b.empty() ? hlsl::double3(0) : (b.min + b.max) * 0.5;
    double radius = b.empty() ? 1.0 : glm::length(b.max - b.min) * 0.5;
    if (!(radius > 0)) radius = 1.0;          // a single point: frame a unit sphere around it
    const double fov_y = 0.7853981633974483;  // 45 degrees
    // The sphere fits the vertical fov at distance r / sin(fov_y / 2), the horizontal one at
    // r / sin(fov_x / 2); 5% margin.
    const double fov_x = 2 * std::atan(std::tan(fov_y / 2) * aspect);
    const double distance = 1.05 * radius / std::sin(std::min(fov_y, fov_x) / 2);
    const hlsl::double3 dir = glm::normalize(from);
    const hlsl::double3 eye = centre + dir * distance;
    // Up is +Y unless we look straight along it.
    const hlsl::double3 up = std::fabs(dir.y) > 0.999 ? hlsl::double3(0, 0, -1) : hlsl::double3(0, 1, 0);
    Camera c =
        look_at_camera("auto", eye, centre, up, fov_y, std::max(distance - 1.5 * radius, distance * 1e-3),
                       distance + 1.5 * radius, true);
    return c;
}

}  // namespace softvs::scenes
