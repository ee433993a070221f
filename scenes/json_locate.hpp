// json_locate.hpp — where a key path sits in JSON text, as line and column.
//
// nlohmann::json reports positions only for syntax errors; a scene error found after parsing (a wrong
// type, a bad number, an unknown key) is located by walking the original text along the same path.
#pragma once

#include <string>
#include <variant>
#include <vector>

namespace softvs::scenes {

using JsonStep = std::variant<std::string, std::size_t>;  // an object key or an array index

struct TextPosition {
    int line = 0, column = 0;  // 1-based; 0 when the path was not found
};

// The position of the value at `path` in `text` (which must be valid JSON), or of the key itself when
// `at_key` is set and the last step is a key.
TextPosition locate_json(const std::string& text, const std::vector<JsonStep>& path, bool at_key = false);

}  // namespace softvs::scenes
