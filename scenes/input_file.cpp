#include "input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "limits.hpp"

namespace softvs::scenes {
namespace {}  // namespace

const char* describe_file_type(unsigned mode) {
    if (S_ISDIR(mode)) return "a directory";
    if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
    if (S_ISCHR(mode)) return "a character device";
    if (S_ISBLK(mode)) return "a block device";
    if (S_ISSOCK(mode)) return "a socket";
    return "not a regular file";
}

namespace {

// Closes the descriptor on every path out of read_input_file.
struct Descriptor {
    int fd;
    ~Descriptor() {
        if (fd >= 0) ::close(fd);
    }
};

}  // namespace

std::string describe_errno(int error) {
    switch (error) {
        case ENOENT:
            return "no such file";
        case ENOTDIR:
            return "a component of the path is not a directory";
        case ELOOP:
            return "too many levels of symbolic links (a symlink loop?)";
        case EACCES:
            return "permission denied";
        case ENAMETOOLONG:
            return "the file name is too long";
        case EISDIR:
            return "is a directory";
        default:
            return std::strerror(error);
    }
}

bool regular_file_id(const std::filesystem::path& path, FileId& id) {
    struct stat st {};
    if (::stat(path.c_str(), &st) != 0) {
        if (errno == ENOENT) return false;
        throw SceneError(path.string() + ": " + describe_errno(errno));
    }
    if (!S_ISREG(st.st_mode))
        throw SceneError(path.string() + ": is " + describe_file_type(st.st_mode) +
                         "; softvs reads and replaces only regular files");
    id = {std::uint64_t(st.st_dev), std::uint64_t(st.st_ino)};
    return true;
}

InputFile read_input_file(const std::filesystem::path& file, std::uint64_t max_bytes,
                          const std::string& role) {
    const std::string name = file.string();
    // O_NONBLOCK: opening a FIFO with no writer returns at once instead of waiting for one.
    Descriptor d{::open(file.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY)};
    if (d.fd < 0) throw SceneError(name + ": cannot open " + role + ": " + describe_errno(errno));
    struct stat st {};
    if (::fstat(d.fd, &st) != 0)
        throw SceneError(name + ": cannot inspect " + role + ": " + describe_errno(errno));
    if (!S_ISREG(st.st_mode))
        throw SceneError(name + ": " + role + " is " + describe_file_type(st.st_mode) +
                         "; softvs reads only regular files");
    const std::uint64_t size = std::uint64_t(st.st_size);
    if (size > max_bytes)
        throw LimitError(name + ": " + role + " is " + format_bytes(size) + ", more than the limit of " +
                         format_bytes(max_bytes) + "; raise it with --max-file-size");
    InputFile in;
    in.id = {std::uint64_t(st.st_dev), std::uint64_t(st.st_ino)};
    in.bytes.resize(std::size_t(size));
    std::size_t done = 0;
    while (done < in.bytes.size()) {
        const ssize_t n = ::read(d.fd, in.bytes.data() + done, in.bytes.size() - done);
        if (n < 0 && errno == EINTR) continue;
        if (n < 0) throw SceneError(name + ": cannot read " + role + ": " + describe_errno(errno));
        if (n == 0) break;  // shrank while being read: what is there is what was read
        done += std::size_t(n);
    }
    in.bytes.resize(done);
    return in;
}

}  // namespace softvs::scenes
