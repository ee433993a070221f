#include "interrupt.hpp"

#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cstring>
#include <stdexcept>

namespace softvs::interrupt {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;  // PATH_MAX on Linux

struct Slot {
    std::atomic<bool> used{false};   // claimed by a Temporary
    std::atomic<bool> armed{false};  // path is complete: the handler may read it
    char path[kPathBytes];
};
Slot g_slots[kSlots];
std::atomic<bool> g_installed{false};
enum Phase { kWorking, kCommitting, kCommitted };
std::atomic<int> g_phase{kWorking};
std::atomic<int> g_held{0};  // a signal that came while committing

void on_signal(int sig) {
    const int phase = g_phase.load();
    if (phase == kCommitting) {
        g_held.store(sig);
        return;
    }
    for (Slot& s : g_slots)
        if (s.armed.load()) ::unlink(s.path);
    ::_exit(phase == kCommitted ? 0 : 128 + sig);
}

}  // namespace

void install() {
    if (g_installed.exchange(true)) return;
    struct sigaction sa {};
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaddset(&sa.sa_mask, SIGINT);  // one handler at a time
    sigaddset(&sa.sa_mask, SIGTERM);
    sigaction(SIGINT, &sa, nullptr);
    sigaction(SIGTERM, &sa, nullptr);
}

void begin_commit() { g_phase.store(kCommitting); }

void end_commit(bool succeeded, bool last) {
    g_phase.store(succeeded && last ? kCommitted : kWorking);
    if (const int held = g_held.exchange(0); held != 0) on_signal(held);
}

Temporary::Temporary(const std::string& path) : slot_(-1) {
    if (path.size() >= kPathBytes) throw std::length_error("temporary path too long: " + path);
    for (int i = 0; i < kSlots && slot_ < 0; ++i)
        if (!g_slots[i].used.exchange(true)) slot_ = i;
    if (slot_ < 0) throw std::length_error("more than 64 temporary files at once");
    std::memcpy(g_slots[slot_].path, path.c_str(), path.size() + 1);
    g_slots[slot_].armed.store(true);
}

Temporary::~Temporary() {
    g_slots[slot_].armed.store(false);
    g_slots[slot_].used.store(false);
}

}  // namespace softvs::interrupt
