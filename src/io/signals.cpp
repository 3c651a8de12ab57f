#include "stripes/io/signals.hpp"

#include <petscsys.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdio>
#include <cstring>

namespace stripes::io {
namespace {

constexpr int kSlots = 64;
constexpr std::size_t kPathMax = 4096;
struct Slot {
  volatile std::sig_atomic_t used = 0;
  char path[kPathMax];
};
Slot g_slots[kSlots];

volatile std::sig_atomic_t g_pipe = 0;
volatile std::sig_atomic_t* volatile g_stop_flag = nullptr;

const int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP, SIGQUIT};

void write_all(const char* s) {
  std::size_t n = std::strlen(s);
  while (n > 0) {
    const ssize_t w = ::write(2, s, n);
    if (w <= 0) return;
    s += w, n -= static_cast<std::size_t>(w);
  }
}

// Only async-signal-safe calls: unlink, write, signal, raise.
extern "C" void on_terminate(int sig) {
  volatile std::sig_atomic_t* flag = g_stop_flag;
  if (flag && !*flag) {
    *flag = 1;
    return;
  }
  for (Slot& s : g_slots)
    if (s.used) ::unlink(s.path);
  char line[64] = "stripes: stopped by signal ";
  std::size_t n = std::strlen(line);
  char digits[8];
  int k = 0;
  for (int v = sig; v > 0 && k < 7; v /= 10) digits[k++] = static_cast<char>('0' + v % 10);
  while (k > 0) line[n++] = digits[--k];
  line[n++] = '\n';
  line[n] = '\0';
  write_all(line);
  std::signal(sig, SIG_DFL);
  std::raise(sig);
}

extern "C" void on_pipe(int) { g_pipe = 1; }

void set(int sig, void (*handler)(int)) {
  struct sigaction sa {};
  sa.sa_handler = handler;
  sigemptyset(&sa.sa_mask);
  sa.sa_flags = SA_RESTART;
  sigaction(sig, &sa, nullptr);
}

}  // namespace

void install_signal_handlers() {
  PetscPopSignalHandler();
  set(SIGPIPE, on_pipe);
  for (int s : kStopSignals) set(s, on_terminate);
}

void catch_stop_signals(volatile std::sig_atomic_t* flag) {
  g_stop_flag = flag;
  for (int s : kStopSignals) set(s, on_terminate);
}

bool pipe_closed() { return g_pipe != 0; }

int remove_on_signal(const std::string& path) {
  if (path.size() + 1 > kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i)
    if (!g_slots[i].used) {
      std::memcpy(g_slots[i].path, path.c_str(), path.size() + 1);
      std::atomic_signal_fence(std::memory_order_seq_cst);
      g_slots[i].used = 1;
      return i;
    }
  return -1;
}

void forget_on_signal(int handle) {
  if (handle >= 0 && handle < kSlots) g_slots[handle].used = 0;
}

std::string stdout_failure() {
  errno = 0;
  const bool flushed = std::fflush(stdout) == 0;
  const int err = errno;
  if (flushed && !std::ferror(stdout)) return "";
  if (err == EPIPE || (g_pipe && (err == 0 || err == EPIPE))) {
    std::clearerr(stdout);
    return "";
  }
  std::clearerr(stdout);
  return err ? std::strerror(err) : "an earlier write failed";
}

}  // namespace stripes::io
