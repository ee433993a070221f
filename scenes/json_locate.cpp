#include "json_locate.hpp"

#include <cctype>
#include <cstdint>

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
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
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

std::string excerpt(std::string_view text, std::size_t max_chars) {
    if (text.size() <= max_chars) return std::string(text);
    return std::string(text.substr(0, max_chars)) + "... (" + std::to_string(text.size()) + " characters)";
}

}  // namespace softvs::scenes
