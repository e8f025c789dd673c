#include "a3syn/asset/assimp_child.h"

#include <fcntl.h>
#include <poll.h>
#include <pthread.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <new>
#include <vector>

#include "a3syn/asset/asset_wire.h"
#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

#if defined(__SANITIZE_ADDRESS__)
constexpr bool kAddressSanitizer = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr bool kAddressSanitizer = true;
#else
constexpr bool kAddressSanitizer = false;
#endif
#else
constexpr bool kAddressSanitizer = false;
#endif

}  // namespace
}  // namespace a3syn

// The sanitizers' runtime (when linked): libFuzzer registers a callback that saves the current
// input as a crash when a sanitizer reports; a report in the child is the parent's to judge.
// The runtime's own name, declared weak so the call is skipped without a sanitizer.
// NOLINTNEXTLINE(bugprone-reserved-identifier,readability-identifier-naming)
extern "C" void __sanitizer_set_death_callback(void (*)()) __attribute__((weak));

namespace a3syn {
namespace {

// The answer's first byte: what follows the 8-byte length.
enum class Answer : std::uint8_t { Asset, InvalidInput, IoError, UnusableRig, OutOfMemory, Other };

void put_answer(std::vector<std::uint8_t>& out, Answer kind, const void* data, std::size_t n) {
  out.push_back(static_cast<std::uint8_t>(kind));
  const std::uint64_t len = n;
  const auto* l = reinterpret_cast<const std::uint8_t*>(&len);
  out.insert(out.end(), l, l + sizeof len);
  const auto* d = static_cast<const std::uint8_t*>(data);
  out.insert(out.end(), d, d + n);
}

void put_text(std::vector<std::uint8_t>& out, Answer kind, const char* text) {
  put_answer(out, kind, text, std::strlen(text));
}

bool write_all(int fd, const std::uint8_t* p, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, p, n);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    n -= static_cast<std::size_t>(w);
  }
  return true;
}

[[noreturn]] void child_main(int fd, const std::function<RiggedAsset()>& import,
                             const ImportLimits& limits, const sigset_t& caller_mask) {
  // The parent's handlers remove its temporary files (core/temp_cleanup.h): not the child's.
  // A crash ends the child by its signal, which the parent reports, rather than through a
  // sanitizer's or libFuzzer's handler (which would record the parent's input as theirs).
  // Every signal is blocked since before fork(), so none reaches those handlers here; the
  // caller's mask comes back once they are gone (a Ctrl-C that arrived meanwhile is pending
  // and ends the child by its default action).
  for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE, SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT})
    std::signal(sig, SIG_DFL);
  ::pthread_sigmask(SIG_SETMASK, &caller_mask, nullptr);
  if (__sanitizer_set_death_callback) __sanitizer_set_death_callback(nullptr);
  // The child speaks through the pipe only: what a crash prints (glibc's "double free or
  // corruption", a sanitizer's report of assimp's own errors) would break the parent's
  // one-line error.
  if (const int null = ::open("/dev/null", O_WRONLY | O_CLOEXEC); null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
    ::close(null);
  }
  if (limits.cpu_seconds > 0) {
    const rlim_t s = static_cast<rlim_t>(limits.cpu_seconds);
    const rlimit cpu{s, s + 1};  // SIGXCPU at the limit, SIGKILL a second later
    ::setrlimit(RLIMIT_CPU, &cpu);
  }
  if (limits.address_space_bytes > 0 && !kAddressSanitizer) {
    const rlimit as{limits.address_space_bytes, limits.address_space_bytes};
    ::setrlimit(RLIMIT_AS, &as);
  }
  std::vector<std::uint8_t> out;
  try {
    const std::vector<std::uint8_t> asset = encode_asset(import());
    put_answer(out, Answer::Asset, asset.data(), asset.size());
  } catch (const InvalidInput& e) {
    put_text(out, Answer::InvalidInput, e.what());
  } catch (const IoError& e) {
    put_text(out, Answer::IoError, e.what());
  } catch (const UnusableRig& e) {
    put_text(out, Answer::UnusableRig, e.what());
  } catch (const std::bad_alloc&) {
    out.clear();
    put_text(out, Answer::OutOfMemory, "");
  } catch (const std::exception& e) {
    put_text(out, Answer::Other, e.what());
  } catch (...) {
    put_text(out, Answer::Other, "an unknown exception");
  }
  // _exit: no atexit handlers, no leak check, no flushing of the parent's stdio buffers.
  ::_exit(write_all(fd, out.data(), out.size()) ? 0 : 3);
}

// Reads until the child closes its end or the deadline passes; false on timeout.
bool read_answer(int fd, std::vector<std::uint8_t>& out, int wall_seconds) {
  using Clock = std::chrono::steady_clock;
  const auto deadline = Clock::now() + std::chrono::seconds(wall_seconds);
  std::uint8_t buf[1 << 16];
  for (;;) {
    int wait_ms = -1;
    if (wall_seconds > 0) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now()).count();
      if (left <= 0) return false;
      wait_ms = static_cast<int>(std::min<long long>(left, 1 << 30));
    }
    pollfd p{fd, POLLIN, 0};
    const int ready = ::poll(&p, 1, wait_ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready < 0) return true;  // treated as the end; the exit status tells the rest
    if (ready == 0) continue;    // the deadline check above ends the wait
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return true;
    out.insert(out.end(), buf, buf + n);
  }
}

int wait_child(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  return status;
}

}  // namespace

RiggedAsset import_in_child(const std::function<RiggedAsset()>& import, const std::string& name,
                            const ImportLimits& limits) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw IoError(name + ": cannot start the assimp import (pipe: " + std::strerror(errno) + ")");
  // What this process buffered must not be written twice, once by the child (assimp's assert
  // handler writes to std::cerr, which flushes std::cout first).
  std::fflush(nullptr);
  // All signals blocked across fork(): a SIGINT or SIGTERM between fork() and the child's reset
  // of its handlers would run the parent's temporary-file cleanup in the child (removing files
  // the parent is still writing). The parent's mask is restored right after.
  //
  // fork() in a process with threads (TBB's workers, a caller's own): the child has only this
  // thread, and a lock another thread held at the fork stays locked in it (glibc's malloc
  // and stdio take theirs across fork(); a library's own do not). The import runs on this one
  // thread, but a child that waits on such a lock forever is ended by limits.wall_seconds:
  // the parent kills it and the file is bad input naming that limit (RLIMIT_CPU does not see
  // a wait).
  sigset_t all, caller_mask;
  sigfillset(&all);
  ::pthread_sigmask(SIG_SETMASK, &all, &caller_mask);
  const pid_t pid = ::fork();
  const int fork_errno = errno;
  if (pid == 0) {
    ::close(fds[0]);
    child_main(fds[1], import, limits, caller_mask);
  }
  ::pthread_sigmask(SIG_SETMASK, &caller_mask, nullptr);
  if (pid < 0) {
    const int err = fork_errno;
    ::close(fds[0]);
    ::close(fds[1]);
    throw IoError(name + ": cannot start the assimp import (fork: " + std::strerror(err) + ")");
  }
  ::close(fds[1]);
  std::vector<std::uint8_t> answer;
  const bool finished = read_answer(fds[0], answer, limits.wall_seconds);
  ::close(fds[0]);
  if (!finished) ::kill(pid, SIGKILL);
  const int status = wait_child(pid);
  if (!finished)
    throw InvalidInput("assimp took longer than " + std::to_string(limits.wall_seconds) +
                       " s reading " + name);
  if (WIFSIGNALED(status) && WTERMSIG(status) == SIGXCPU)
    throw InvalidInput("assimp ran past its CPU-time limit (" + std::to_string(limits.cpu_seconds) +
                       " s) reading " + name);
  if (WIFSIGNALED(status))
    throw InvalidInput("assimp crashed reading " + name + " (signal " +
                       std::to_string(WTERMSIG(status)) + ")");
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::uint64_t len = 0;
  if (code != 0 || answer.size() < 1 + sizeof len)
    throw InvalidInput("assimp crashed reading " + name + " (exit status " + std::to_string(code) +
                       ")");
  std::memcpy(&len, answer.data() + 1, sizeof len);
  if (len != answer.size() - 1 - sizeof len)
    throw InvalidInput("assimp crashed reading " + name + " (a truncated answer)");
  const std::uint8_t* body = answer.data() + 1 + sizeof len;
  const std::string text(reinterpret_cast<const char*>(body), static_cast<std::size_t>(len));
  switch (static_cast<Answer>(answer[0])) {
    case Answer::Asset:
      return decode_asset(body, static_cast<std::size_t>(len), name);
    case Answer::InvalidInput:
      throw InvalidInput(text);
    case Answer::IoError:
      throw IoError(text);
    case Answer::UnusableRig:
      throw UnusableRig(text);
    case Answer::OutOfMemory:
      throw InvalidInput(
          "assimp ran out of memory reading " + name +
          (kAddressSanitizer || limits.address_space_bytes == 0
               ? std::string()
               : " (limit " + std::to_string(limits.address_space_bytes >> 20) + " MiB)"));
    case Answer::Other:
      throw InvalidInput(name + ": assimp cannot import it: " + text);
  }
  throw InvalidInput("assimp crashed reading " + name + " (an unknown answer)");
}

}  // namespace a3syn
