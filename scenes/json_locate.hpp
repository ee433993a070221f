// json_locate.hpp — where a key path sits in JSON text, as line and column; and the guards that run
// on JSON text before it is parsed.
//
// nlohmann::json reports positions only for syntax errors; a scene error found after parsing (a wrong
// type, a bad number, an unknown key) is located by walking the original text along the same path.
// The walk is iterative and reads keys with their escapes decoded, so no nesting depth or spelling of
// a key loses the position.
#pragma once

#include <cstddef>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace softvs::scenes {

using JsonStep = std::variant<std::string, std::size_t>;  // an object key or an array index

struct TextPosition {
    int line = 0, column = 0;  // 1-based; 0 when the path was not found
};

// The position of the value at `path` in `text` (which must be valid JSON), or of the key itself when
// `at_key` is set and the last step is a key. A UTF-8 byte-order mark at the start is skipped.
TextPosition locate_json(std::string_view text, const std::vector<JsonStep>& path, bool at_key = false);

// Line and column of a byte offset (columns count bytes, from 1).
TextPosition position_of(std::string_view text, std::size_t offset);

// The offset of the first bracket that nests deeper than `max_depth`, or npos. Runs before any
// parser, all of which recurse (or build values that are destroyed recursively) per level.
std::size_t find_nesting_deeper_than(std::string_view text, int max_depth);

// The offset of the first NUL byte, or npos: nlohmann stops reading there, so text after one would
// be ignored without a word.
std::size_t find_nul(std::string_view text);

// The offset of the first key that repeats a key of the same object (valid JSON text), with the key
// in `key`, or npos. JSON parsers keep one of the two values silently.
std::size_t find_duplicate_key(std::string_view text, std::string& key);

// `text` with each run of more than `max_chars` non-space characters (a data URI, a long path) cut
// by excerpt(): the words of a message survive, its long values do not.
std::string shorten_words(std::string_view text, std::size_t max_chars = 60);

// The guards a JSON file passes before it is parsed (nesting at most `max_depth`, no NUL byte) and
// after (no duplicate key); each throws SceneError naming `source` and, if `positions`, the line and
// column.
void guard_json_before_parsing(std::string_view text, const std::string& source, int max_depth,
                               bool positions);
void guard_json_after_parsing(std::string_view text, const std::string& source, bool positions);

// At most `max_chars` of `text`, with "..." and the full length when it was cut: messages quote
// what they refuse, never all of a 100 KB value.
std::string excerpt(std::string_view text, std::size_t max_chars = 60);

// "a, b, c": a list of names for a message.
std::string join(const std::vector<std::string>& names);

}  // namespace softvs::scenes
