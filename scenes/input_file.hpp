// input_file.hpp — reading a file someone else made, safely.
//
// Only regular files are read: a FIFO would block forever, a device (/dev/zero) never ends, a
// directory is not data. The file is opened non-blocking and checked with fstat on the open
// descriptor (not by name first, which could change in between), its size is checked against the
// limit before a byte is allocated, and every failure is a SceneError naming the path.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>

namespace softvs::scenes {

// Which file a path names, to tell when an output would overwrite an input.
struct FileId {
    std::uint64_t device = 0, inode = 0;
    auto operator<=>(const FileId&) const = default;
};

struct InputFile {
    std::string bytes;
    FileId id;
};

// Reads all of a regular file of at most `max_bytes` bytes. `role` says what the file is for the
// message ("the scene file", "buffer URI \"a.bin\""); the message always starts with the path.
InputFile read_input_file(const std::filesystem::path& file, std::uint64_t max_bytes,
                          const std::string& role = "the file");

// What is at `path`, following symlinks: a regular file's identity, or nothing (absent). Throws
// SceneError for a symlink loop or a path that cannot be inspected.
bool regular_file_id(const std::filesystem::path& path, FileId& id);

// "a directory", "a FIFO (named pipe)", "a character device", ... for a stat st_mode.
const char* describe_file_type(unsigned mode);

// The message for an errno from opening or inspecting `path` ("no such file", "symlink loop", ...).
std::string describe_errno(int error);

}  // namespace softvs::scenes
