// fuzz_cli — softvs's command-line parser on arbitrary arguments: the input split on NUL bytes is
// argv[1..]. A CLI::ParseError is a rejection (help and version requests included), as softvs
// reports it; anything else escaping, or a sanitizer report, is a bug. tools/fuzz.sh runs it from
// the source tree, so the seeds' file names exist.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "tools/command_line.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    std::vector<std::string> args{"softvs"};
    const char* text = reinterpret_cast<const char*>(data);
    std::size_t begin = 0;
    for (std::size_t i = 0; i <= size; ++i)
        if (i == size || data[i] == 0) {
            if (size > 0) args.emplace_back(text + begin, i - begin);
            begin = i + 1;
        }
    std::vector<const char*> argv;
    for (const std::string& a : args) argv.push_back(a.c_str());
    argv.push_back(nullptr);
    try {
        softvs::cli::parse_command_line(int(args.size()), argv.data());
    } catch (const CLI::ParseError&) {
    }
    return 0;
}
