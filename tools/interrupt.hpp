// interrupt.hpp — SIGINT and SIGTERM end softvs cleanly: temporary files are removed, the exit
// code is 128 + the signal (130, 143), as a shell reports a process killed by it.
//
// The handler can only use async-signal-safe calls, so the paths to remove live in a fixed table
// set up before any temporary exists. This is the one process-wide state in softvs: signals are
// process-wide.
#pragma once

#include <string>

namespace softvs::interrupt {

// Installs the handlers (once; later calls do nothing).
void install();

// A file the handler removes if the process is interrupted while it exists. Throws
// std::length_error when the table is full or the path is too long for it.
class Temporary {
  public:
    explicit Temporary(const std::string& path);
    ~Temporary();  // forgets the path (does not remove the file)
    Temporary(const Temporary&) = delete;
    Temporary& operator=(const Temporary&) = delete;

  private:
    int slot_;
};

}  // namespace softvs::interrupt
