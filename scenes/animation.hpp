// animation.hpp — glTF animations: samplers evaluated at a time, as the glTF 2.0 specification's
// Appendix C ("Interpolation") defines them, and the node poses they give.
//
//   STEP         the value of the keyframe at or before t
//   LINEAR       (1 - s) v_k + s v_k+1 with s = (t - t_k) / (t_k+1 - t_k); a rotation by slerp, the
//                shorter way round (v_k+1 negated when the two quaternions' dot is negative)
//   CUBICSPLINE  the cubic Hermite spline through v_k and v_k+1 with the tangents b_k (out of k) and
//                a_k+1 (into k+1), each scaled by t_k+1 - t_k; a rotation normalised after
// Before the first keyframe a sampler gives the first value, after the last the last one. Everything
// is in double, from the file's floats.
#pragma once

#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace softvs::scenes {

enum class KeyInterpolation { step, linear, cubic_spline };

struct AnimationSampler {
    std::vector<double> times;   // strictly increasing, >= 0
    std::vector<double> values;  // components per key: 1 value, or 3 (in-tangent, value, out-tangent)
                                 // for CUBICSPLINE; `components` numbers each
    int components = 1;
    KeyInterpolation interpolation = KeyInterpolation::linear;
};

// The sampler's value at time t (components numbers). `rotation`: the values are quaternions
// (x, y, z, w), interpolated by slerp (LINEAR) and normalised (CUBICSPLINE).
std::vector<double> sample(const AnimationSampler& sampler, double t, bool rotation);

// Spherical linear interpolation between unit quaternions a and b (x, y, z, w), the shorter way.
std::array<double, 4> slerp(std::array<double, 4> a, std::array<double, 4> b, double s);

enum class AnimatedPath { translation, rotation, scale, weights };

struct AnimationChannel {
    int sampler = 0;
    int node = 0;
    AnimatedPath path = AnimatedPath::translation;
};

struct Animation {
    std::string name;
    std::vector<AnimationSampler> samplers;
    std::vector<AnimationChannel> channels;
    double duration() const;  // the last keyframe time of its samplers
};

// What an animation sets on a node at one time: the properties it animates, the others absent
// (the node's own values apply).
struct NodePose {
    std::optional<std::array<double, 3>> translation, scale;
    std::optional<std::array<double, 4>> rotation;
    std::optional<std::vector<double>> weights;
};

std::map<int, NodePose> pose_at(const Animation& animation, double t);

// What `softvs info` lists.
struct AnimationSummary {
    std::string name;
    double duration = 0;
    std::size_t channels = 0;
};

}  // namespace softvs::scenes
