#include "json_locate.hpp"

#include <cctype>

namespace softvs::scenes {
namespace {

class Walker {
  public:
    explicit Walker(const std::string& t) : t_(t) {}

    void ws() {
        while (i_ < t_.size() && std::isspace(static_cast<unsigned char>(t_[i_]))) ++i_;
    }
    bool eat(char c) {
        ws();
        if (i_ < t_.size() && t_[i_] == c) return ++i_, true;
        return false;
    }
    std::string string() {  // at an opening quote; returns the raw (unescaped enough) key
        std::string s;
        ++i_;
        while (i_ < t_.size() && t_[i_] != '"') {
            if (t_[i_] == '\\' && i_ + 1 < t_.size()) s += t_[i_++];
            s += t_[i_++];
        }
        ++i_;
        return s;
    }
    void skip_value() {
        ws();
        if (i_ >= t_.size()) return;
        const char c = t_[i_];
        if (c == '"') {
            string();
        } else if (c == '{' || c == '[') {
            const char close = c == '{' ? '}' : ']';
            ++i_;
            if (eat(close)) return;
            do {
                if (c == '{') {
                    ws();
                    string();
                    eat(':');
                }
                skip_value();
            } while (eat(','));
            eat(close);
        } else {
            while (i_ < t_.size() && t_[i_] != ',' && t_[i_] != '}' && t_[i_] != ']' &&
                   !std::isspace(static_cast<unsigned char>(t_[i_])))
                ++i_;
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
    const std::string& t_;
    std::size_t i_ = 0;
};

}  // namespace

TextPosition locate_json(const std::string& text, const std::vector<JsonStep>& path, bool at_key) {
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
    TextPosition p{1, 1};
    for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
        if (text[i] == '\n')
            ++p.line, p.column = 1;
        else
            ++p.column;
    }
    return p;
}

}  // namespace softvs::scenes
