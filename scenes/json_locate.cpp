#include "json_locate.hpp"

#include <cctype>
#include <cstdint>
#include <set>

#include "scene_error.hpp"

namespace softvs::scenes {
namespace {

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\n' || c == '\r'; }

void append_utf8(std::string& s, std::uint32_t cp) {
    if (cp < 0x80) {
        s += char(cp);
    } else if (cp < 0x800) {
        s += char(0xC0 | (cp >> 6)), s += char(0x80 | (cp & 0x3F));
    } else if (cp < 0x10000) {
        s += char(0xE0 | (cp >> 12)), s += char(0x80 | ((cp >> 6) & 0x3F)), s += char(0x80 | (cp & 0x3F));
    } else {
        s += char(0xF0 | (cp >> 18)), s += char(0x80 | ((cp >> 12) & 0x3F));
        s += char(0x80 | ((cp >> 6) & 0x3F)), s += char(0x80 | (cp & 0x3F));
    }
}

class Walker {
  public:
    explicit Walker(std::string_view t) : t_(t) {
        if (t_.substr(0, 3) == "\xEF\xBB\xBF") i_ = 3;  // the BOM nlohmann accepts
    }

    void ws() {
        while (i_ < t_.size() && is_space(t_[i_])) ++i_;
    }
    bool eat(char c) {
        ws();
        if (i_ < t_.size() && t_[i_] == c) return ++i_, true;
        return false;
    }
    // At an opening quote: the string's value, escapes decoded (so "\u0061" matches the key "a").
    std::string string() {
        std::string s;
        ++i_;
        while (i_ < t_.size() && t_[i_] != '"') {
            if (t_[i_] != '\\' || i_ + 1 >= t_.size()) {
                s += t_[i_++];
                continue;
            }
            const char e = t_[i_ + 1];
            i_ += 2;
            switch (e) {
                case 'b':
                    s += '\b';
                    break;
                case 'f':
                    s += '\f';
                    break;
                case 'n':
                    s += '\n';
                    break;
                case 'r':
                    s += '\r';
                    break;
                case 't':
                    s += '\t';
                    break;
                case 'u': {
                    std::uint32_t cp = hex4();
                    if (cp >= 0xD800 && cp < 0xDC00 && t_.substr(i_, 2) == "\\u") {  // a surrogate pair
                        i_ += 2;
                        cp = 0x10000 + ((cp - 0xD800) << 10) + (hex4() - 0xDC00);
                    }
                    append_utf8(s, cp);
                    break;
                }
                default:
                    s += e;  // \" \\ \/
            }
        }
        ++i_;
        return s;
    }
    // Skips one value of any depth without recursion: strings are skipped whole, brackets counted.
    void skip_value() {
        ws();
        std::size_t depth = 0;
        while (i_ < t_.size()) {
            const char c = t_[i_];
            if (c == '"') {
                string();
            } else if (c == '{' || c == '[') {
                ++depth, ++i_;
            } else if (c == '}' || c == ']') {
                if (depth == 0) return;
                --depth, ++i_;
            } else if (c == ',' && depth == 0) {
                return;
            } else {
                ++i_;
            }
            if (depth == 0) {
                ws();
                if (i_ >= t_.size() || t_[i_] == ',' || t_[i_] == '}' || t_[i_] == ']') return;
            }
        }
    }
    // Moves to the value of `key` in the object here; false if absent.
    bool key(const std::string& k, std::size_t& key_at) {
        if (!eat('{')) return false;
        if (eat('}')) return false;
        do {
            ws();
            key_at = i_;
            const std::string name = string();
            eat(':');
            if (name == k) return ws(), true;
            skip_value();
        } while (eat(','));
        return false;
    }
    bool element(std::size_t n) {
        if (!eat('[')) return false;
        if (eat(']')) return false;
        for (std::size_t k = 0; k < n; ++k) {
            skip_value();
            if (!eat(',')) return false;
        }
        ws();
        return true;
    }
    std::size_t pos() const { return i_; }
    void seek(std::size_t i) { i_ = i; }

  private:
    std::uint32_t hex4() {
        std::uint32_t v = 0;
        for (int k = 0; k < 4 && i_ < t_.size(); ++k, ++i_) {
            const char h = t_[i_];
            v = v * 16 + std::uint32_t(std::isdigit(static_cast<unsigned char>(h))
                                           ? h - '0'
                                           : (std::tolower(h) - 'a' + 10) & 15);
        }
        return v;
    }

    std::string_view t_;
    std::size_t i_ = 0;
};

}  // namespace

TextPosition position_of(std::string_view text, std::size_t offset) {
    TextPosition p{1, 1};
    const std::size_t start = text.substr(0, 3) == "\xEF\xBB\xBF" ? 3 : 0;  // a BOM is not a column
    for (std::size_t i = start; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n')
            ++p.line, p.column = 1;
        else
            ++p.column;
    }
    return p;
}

TextPosition locate_json(std::string_view text, const std::vector<JsonStep>& path, bool at_key) {
    Walker w(text);
    w.ws();
    std::size_t offset = w.pos(), key_at = 0;
    for (std::size_t s = 0; s < path.size(); ++s) {
        const bool ok = std::holds_alternative<std::string>(path[s])
                            ? w.key(std::get<std::string>(path[s]), key_at)
                            : w.element(std::get<std::size_t>(path[s]));
        if (!ok) return {};
        offset = (at_key && s + 1 == path.size() && std::holds_alternative<std::string>(path[s])) ? key_at
                                                                                                  : w.pos();
    }
    return position_of(text, offset);
}

std::size_t find_nesting_deeper_than(std::string_view text, int max_depth) {
    int depth = 0;
    bool in_string = false;
    for (std::size_t i = 0; i < text.size(); ++i) {
        const char c = text[i];
        if (in_string) {
            if (c == '\\')
                ++i;
            else if (c == '"')
                in_string = false;
        } else if (c == '"') {
            in_string = true;
        } else if (c == '{' || c == '[') {
            if (++depth > max_depth) return i;
        } else if ((c == '}' || c == ']') && depth > 0) {
            --depth;
        }
    }
    return std::string_view::npos;
}

std::size_t find_nul(std::string_view text) { return text.find('\0'); }

std::size_t find_duplicate_key(std::string_view text, std::string& key) {
    struct Frame {
        bool object, want_key;
        std::set<std::string> keys;
    };
    std::vector<Frame> stack;
    Walker w(text);
    for (std::size_t i = w.pos(); i < text.size();) {
        const char c = text[i];
        if (c == '"') {
            const std::size_t at = i;
            Walker s(text);
            s.seek(i);
            std::string value = s.string();
            i = s.pos();
            if (!stack.empty() && stack.back().object && stack.back().want_key) {
                stack.back().want_key = false;
                if (!stack.back().keys.insert(value).second) return key = std::move(value), at;
            }
            continue;
        }
        if (c == '{' || c == '[') stack.push_back({c == '{', c == '{', {}});
        if ((c == '}' || c == ']') && !stack.empty()) stack.pop_back();
        if (c == ',' && !stack.empty() && stack.back().object) stack.back().want_key = true;
        ++i;
    }
    return std::string_view::npos;
}

std::string shorten_words(std::string_view text, std::size_t max_chars) {
    std::string out;
    std::size_t i = 0;
    while (i < text.size()) {
        std::size_t j = i;
        while (j < text.size() && !is_space(text[j])) ++j;
        out += excerpt(text.substr(i, j - i), max_chars);
        while (j < text.size() && is_space(text[j])) out += text[j++];
        i = j;
    }
    return out;
}

namespace {
std::string where(std::string_view text, const std::string& source, std::size_t at, bool positions) {
    if (!positions) return source + ": at byte " + std::to_string(at) + " of the JSON";
    const TextPosition p = position_of(text, at);
    return source + ":" + std::to_string(p.line) + ":" + std::to_string(p.column);
}
}  // namespace

void guard_json_before_parsing(std::string_view text, const std::string& source, int max_depth,
                               bool positions) {
    if (const std::size_t at = find_nesting_deeper_than(text, max_depth); at != std::string_view::npos)
        throw SceneError(where(text, source, at, positions) + ": the JSON nests deeper than " +
                         std::to_string(max_depth) + " levels");
    if (const std::size_t at = find_nul(text); at != std::string_view::npos)
        throw SceneError(where(text, source, at, positions) + ": a NUL byte; JSON text cannot hold one");
}

void guard_json_after_parsing(std::string_view text, const std::string& source, bool positions) {
    std::string key;
    if (const std::size_t at = find_duplicate_key(text, key); at != std::string_view::npos)
        throw SceneError(where(text, source, at, positions) + ": the key \"" + excerpt(key) +
                         "\" appears twice in one object; which value was meant?");
}

std::string join(const std::vector<std::string>& names) {
    std::string s;
    for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
    return s;
}

std::string excerpt(std::string_view text, std::size_t max_chars) {
    if (text.size() <= max_chars) return std::string(text);
    return std::string(text.substr(0, max_chars)) + "... (" + std::to_string(text.size()) + " characters)";
}

}  // namespace softvs::scenes
