#include "animation.hpp"

#include <algorithm>
#include <cmath>

namespace softvs::scenes {
namespace {

double dot4(const std::array<double, 4>& a, const std::array<double, 4>& b) {
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3];
}

std::array<double, 4> normalized(std::array<double, 4> q) {
    const double n = std::sqrt(dot4(q, q));
    if (n > 0)
        for (double& c : q) c /= n;
    return q;
}

// Element e (the value, or a tangent of a CUBICSPLINE key) of key k.
std::vector<double> element(const AnimationSampler& s, std::size_t k, int e) {
    const std::size_t per_key = s.interpolation == KeyInterpolation::cubic_spline ? 3 : 1;
    const std::size_t first = (k * per_key + std::size_t(e)) * std::size_t(s.components);
    return {s.values.begin() + std::ptrdiff_t(first),
            s.values.begin() + std::ptrdiff_t(first + s.components)};
}

int value_element(const AnimationSampler& s) {
    return s.interpolation == KeyInterpolation::cubic_spline ? 1 : 0;
}

std::vector<double> cubic(const AnimationSampler& s, std::size_t k, double u, double span) {
    // Appendix C: (2u^3 - 3u^2 + 1) v_k + span (u^3 - 2u^2 + u) b_k + (-2u^3 + 3u^2) v_k+1
    //             + span (u^3 - u^2) a_k+1
    const double u2 = u * u, u3 = u2 * u;
    const std::vector<double> v0 = element(s, k, 1), b0 = element(s, k, 2), v1 = element(s, k + 1, 1),
                              a1 = element(s, k + 1, 0);
    std::vector<double> out(std::size_t(s.components));
    for (std::size_t c = 0; c < out.size(); ++c)
        out[c] = (2 * u3 - 3 * u2 + 1) * v0[c] + span * (u3 - 2 * u2 + u) * b0[c] +
                 (-2 * u3 + 3 * u2) * v1[c] + span * (u3 - u2) * a1[c];
    return out;
}

}  // namespace

std::array<double, 4> slerp(std::array<double, 4> a, std::array<double, 4> b, double s) {
    double d = dot4(a, b);
    if (d < 0) {  // the shorter way round: q and -q are the same rotation
        for (double& c : b) c = -c;
        d = -d;
    }
    std::array<double, 4> out;
    if (d > 1 - 1e-12) {  // (nearly) the same rotation: sin(theta) would divide by ~0
        for (int c = 0; c < 4; ++c) out[c] = a[c] + s * (b[c] - a[c]);
        return normalized(out);
    }
    const double theta = std::acos(d), sin_theta = std::sin(theta);
    const double wa = std::sin((1 - s) * theta) / sin_theta, wb = std::sin(s * theta) / sin_theta;
    for (int c = 0; c < 4; ++c) out[c] = wa * a[c] + wb * b[c];
    return out;
}

std::vector<double> sample(const AnimationSampler& s, double t, bool rotation) {
    const std::size_t n = s.times.size();
    const int v = value_element(s);
    if (n == 0) return std::vector<double>(std::size_t(s.components), 0.0);
    if (!(t > s.times.front())) return element(s, 0, v);  // NaN too: never past the keys
    if (!(t < s.times.back())) return element(s, n - 1, v);
    // The keyframe k with times[k] <= t < times[k + 1].
    const std::size_t k =
        std::size_t(std::upper_bound(s.times.begin(), s.times.end(), t) - s.times.begin()) - 1;
    const double span = s.times[k + 1] - s.times[k], u = (t - s.times[k]) / span;
    switch (s.interpolation) {
        case KeyInterpolation::step:
            return element(s, k, 0);
        case KeyInterpolation::linear: {
            const std::vector<double> a = element(s, k, 0), b = element(s, k + 1, 0);
            if (rotation && s.components == 4) {
                const auto q = slerp({a[0], a[1], a[2], a[3]}, {b[0], b[1], b[2], b[3]}, u);
                return {q.begin(), q.end()};
            }
            std::vector<double> out(a.size());
            for (std::size_t c = 0; c < a.size(); ++c) out[c] = (1 - u) * a[c] + u * b[c];
            return out;
        }
        case KeyInterpolation::cubic_spline: {
            std::vector<double> out = cubic(s, k, u, span);
            if (rotation && s.components == 4) {
                const auto q = normalized({out[0], out[1], out[2], out[3]});
                out.assign(q.begin(), q.end());
            }
            return out;
        }
    }
    return {};
}

double Animation::duration() const {
    double d = 0;
    for (const AnimationSampler& s : samplers)
        if (!s.times.empty()) d = std::max(d, s.times.back());
    return d;
}

std::map<int, NodePose> pose_at(const Animation& animation, double t) {
    std::map<int, NodePose> poses;
    for (const AnimationChannel& c : animation.channels) {
        const AnimationSampler& s = animation.samplers[std::size_t(c.sampler)];
        const std::vector<double> v = sample(s, t, c.path == AnimatedPath::rotation);
        NodePose& p = poses[c.node];
        switch (c.path) {
            case AnimatedPath::translation:
                p.translation = {v[0], v[1], v[2]};
                break;
            case AnimatedPath::rotation:
                p.rotation = {v[0], v[1], v[2], v[3]};
                break;
            case AnimatedPath::scale:
                p.scale = {v[0], v[1], v[2]};
                break;
            case AnimatedPath::weights:
                p.weights = v;
                break;
        }
    }
    return poses;
}

}  // namespace softvs::scenes
