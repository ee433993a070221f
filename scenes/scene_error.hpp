// scene_error.hpp — the error of a bad input file: its message names the file and the field.
#pragma once

#include <stdexcept>

namespace softvs::scenes {

// A bad scene file, glTF file or input path: the message names the file, the key path (and line
// and column where known) and says what was expected. Always bad input (exit code 2).
struct SceneError : std::runtime_error {
    using std::runtime_error::runtime_error;
};

}  // namespace softvs::scenes
