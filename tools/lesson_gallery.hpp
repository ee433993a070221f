// lesson_gallery.hpp — `softvs lesson --out DIR`: the lesson's pictures, each made by softvs from a
// shipped scene, and one self-contained HTML page (index.html: the images inside it as data URIs, no
// server, no network) that shows them with the traced values of a few chosen vertices and pixels.
//
//   1. The wrong normal: lambert_world against lambert_wit on the non-uniformly scaled sphere, the
//      normals each program computes, and the angle between them (the gwit-error view).
//   2. Half-Lambert step by step: the values half_lambert observes — N.L, d * 0.5, d + 0.5, d * d —
//      as four images, the result, and the clamped reading (half_lambert_clamped) beside it.
//   3. Gouraud against per-pixel: lambert_wit per vertex and per pixel on spheres of 8 x 4 and
//      64 x 32 segments.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "rasterizer/target.hpp"

namespace softvs::lesson {

struct Picture {
    std::string file;     // "wrong_normal_lambert_world.png"
    std::string caption;  // what it shows, and the command that makes it alone
    RenderTarget image;
};

struct Trace {
    std::string title, command, text;  // the text of `softvs explain` for it
};

struct Section {
    std::string title, text;
    std::vector<Picture> pictures;
    std::vector<Trace> traces;
};

struct Options {
    std::filesystem::path scenes;  // the shipped scenes
    int width = 320, height = 240;
    unsigned threads = 0;
};

std::vector<Section> make_gallery(const Options& options);

// The page: every picture embedded as its PNG bytes (`png` gives them), every trace as text.
std::string to_html(const std::vector<Section>& sections, std::string (*png)(const RenderTarget&));

}  // namespace softvs::lesson
