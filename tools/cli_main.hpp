// cli_main.hpp — the whole command line as a function, so that an executable with the user's own
// programs registered is the user's sources plus this (CMake: softvs_add_cli, docs/library.md).
#pragma once

namespace softvs::cli {

// Parses the arguments, runs the subcommand, and returns the exit code: 0 success, 1 rendering
// failed, 2 usage or bad input. Every program registered before main (SOFTVS_REGISTER_PROGRAM)
// can be named by --program and by scene files.
int main(int argc, char** argv);

}  // namespace softvs::cli
