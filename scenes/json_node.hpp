// json_node.hpp — a cursor over a parsed JSON document that knows where it is: every error names
// the file, the line and column, and the key path ("scene.json:12:18: objects[0].material.difuse:
// unknown key; expected one of: ..."). The scene format (scene.cpp) reads its files through it.
#pragma once

#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "json_locate.hpp"
#include "rasterizer/hlsl.hpp"
#include "scene_error.hpp"

namespace softvs::scenes {

using nlohmann::json;

// The file being read: its name for messages, and its text to find line and column in.
struct Source {
    std::string file;
    std::string text;
};

// A refused value as a message quotes it: scalars briefly, containers by their size (never a dump
// of all of a large or deep value).
inline std::string describe(const json& j) {
    if (j.is_array()) return "an array of " + std::to_string(j.size()) + " elements";
    if (j.is_object()) return "an object with " + std::to_string(j.size()) + " keys";
    return excerpt(j.dump());
}

// A JSON value together with where it is.
class Node {
  public:
    Node(const json& j, std::string path, std::vector<JsonStep> steps, const Source& src)
        : j_(j), path_(std::move(path)), steps_(std::move(steps)), src_(src) {}

    [[noreturn]] void fail(const std::string& what, bool at_key = false) const {
        const TextPosition p = locate_json(src_.text, steps_, at_key);
        const std::string where =
            p.line > 0 ? src_.file + ":" + std::to_string(p.line) + ":" + std::to_string(p.column)
                       : src_.file;
        throw SceneError(where + ": " + (path_.empty() ? "(top level)" : path_) + ": " + what);
    }
    const std::string& path() const { return path_; }
    const Source& source() const { return src_; }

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
                child(it.key()).fail("unknown key; expected one of: " + list, true);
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
    Node element(std::size_t i) const {
        std::vector<JsonStep> steps = steps_;
        steps.emplace_back(i);
        return Node(j_[i], path_ + "[" + std::to_string(i) + "]", std::move(steps), src_);
    }

    double number() const {
        if (!j_.is_number()) fail("expected a number, got " + std::string(j_.type_name()));
        const double v = j_.get<double>();
        if (!std::isfinite(v)) fail("expected a finite number");
        return v;
    }
    double number_in(double lo, double hi, const char* what) const {
        const double v = number();
        if (!(v >= lo && v <= hi)) fail("expected " + std::string(what) + ", got " + describe(j_));
        return v;
    }
    int integer(int lo, int hi) const {
        const std::string expected =
            "expected an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
        if (!j_.is_number_integer()) fail(expected + ", got " + describe(j_));
        // An unsigned value above INT64_MAX would wrap as long long: compare it as unsigned.
        if (j_.is_number_unsigned() && j_.get<std::uint64_t>() > std::uint64_t(hi))
            fail(expected + ", got " + describe(j_));
        const long long v = j_.get<long long>();
        if (v < lo || v > hi) fail(expected + ", got " + describe(j_));
        return int(v);
    }
    // Where this value is, for messages that are not thrown at once ("scene.json:12:5: objects[0].x").
    std::string where() const {
        const TextPosition p = locate_json(src_.text, steps_, false);
        return (p.line > 0 ? src_.file + ":" + std::to_string(p.line) + ":" + std::to_string(p.column)
                           : src_.file) +
               ": " + (path_.empty() ? "(top level)" : path_);
    }
    const json& value() const { return j_; }
    std::vector<std::string> keys() const {
        object();
        std::vector<std::string> k;
        for (auto it = j_.begin(); it != j_.end(); ++it) k.push_back(it.key());
        return k;
    }
    Node key(const std::string& k) const { return child(k); }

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
        fail("expected one of " + list + ", got \"" + excerpt(s) + "\"");
    }
    hlsl::double3 vec3() const {
        array(3, 3);
        return {element(0).number(), element(1).number(), element(2).number()};
    }
    hlsl::double3 colour() const {  // RGB, each >= 0 (values above 1 are allowed: saturate happens later)
        const hlsl::double3 c = vec3();
        for (int i = 0; i < 3; ++i)
            if (c[i] < 0) element(std::size_t(i)).fail("expected a colour component >= 0");
        return c;
    }

  private:
    Node child(const std::string& key) const {
        std::vector<JsonStep> steps = steps_;
        steps.emplace_back(key);
        const std::string shown = excerpt(key);
        return Node(j_.at(key), path_.empty() ? shown : path_ + "." + shown, std::move(steps), src_);
    }

    const json& j_;
    std::string path_;
    std::vector<JsonStep> steps_;
    const Source& src_;
};

}  // namespace softvs::scenes
