#include "a3syn/core/temp_cleanup.h"

#include <fcntl.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdint>
#include <cstring>

namespace a3syn {
namespace {

// A fixed table, so the handler touches no allocator or lock (only async-signal-safe calls:
// atomic loads, unlink, openat, getdents64, rmdir). state: 0 free, 1 being filled, 2 holds a
// file, 3 holds a folder.
constexpr int kSlots = 256;
constexpr std::size_t kPathMax = 4096;
constexpr int kMaxDepth = 16;
struct Slot {
  std::atomic<int> state{0};
  char path[kPathMax];
};
std::array<Slot, kSlots> g_slots;

// The kernel's record of one directory entry (getdents64(2)); glibc's readdir allocates.
struct Dirent64 {
  std::uint64_t ino;
  std::int64_t off;
  unsigned short reclen;
  unsigned char type;
  char name[1];
};

// Removes name under dirfd: a file, or a folder and its tree down to kMaxDepth levels, with
// system calls only. Entries are removed while the folder is read, so it is read again from
// the start until a pass finds nothing more (at most a few passes).
void remove_tree_at(int dirfd, const char* name, int depth) {
  if (::unlinkat(dirfd, name, 0) == 0 || (errno != EISDIR && errno != EPERM)) return;
  if (depth >= kMaxDepth) return;
  const int fd = ::openat(dirfd, name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) return;
  alignas(8) char buf[2048];
  for (int pass = 0; pass < 4; ++pass) {
    bool any = false;
    ::lseek(fd, 0, SEEK_SET);
    for (long n; (n = ::syscall(SYS_getdents64, fd, buf, sizeof buf)) > 0;) {
      for (long off = 0; off < n;) {
        const auto* d = reinterpret_cast<const Dirent64*>(buf + off);
        off += d->reclen;
        if (std::strcmp(d->name, ".") == 0 || std::strcmp(d->name, "..") == 0) continue;
        any = true;
        remove_tree_at(fd, d->name, depth + 1);
      }
    }
    if (!any) break;
  }
  ::close(fd);
  ::unlinkat(dirfd, name, AT_REMOVEDIR);
}

void remove_registered() {
  // errno belongs to the interrupted code.
  const int saved_errno = errno;
  for (Slot& s : g_slots) {
    const int state = s.state.load(std::memory_order_acquire);
    if (state == 2) ::unlink(s.path);
    if (state == 3) remove_tree_at(AT_FDCWD, s.path, 0);
  }
  errno = saved_errno;
}

extern "C" void on_signal(int sig) {
  remove_registered();
  // SA_RESETHAND restored the default action: end by the same signal, as the caller expects.
  ::raise(sig);
}

int register_path(const std::filesystem::path& path, int kind) {
  const std::string& p = path.native();
  if (p.size() >= kPathMax) return -1;
  for (int i = 0; i < kSlots; ++i) {
    int expected = 0;
    if (g_slots[i].state.compare_exchange_strong(expected, 1, std::memory_order_acq_rel)) {
      std::memcpy(g_slots[i].path, p.c_str(), p.size() + 1);
      g_slots[i].state.store(kind, std::memory_order_release);
      return i;
    }
  }
  return -1;
}

}  // namespace

void remove_temp_files_on_signals() {
  static const bool installed = [] {
    struct sigaction sa;
    std::memset(&sa, 0, sizeof(sa));
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = SA_RESETHAND;
    // SIGPIPE too: `a3syn pose ... | head` ends the run when head exits.
    for (int sig : {SIGINT, SIGTERM, SIGHUP, SIGPIPE}) sigaction(sig, &sa, nullptr);
    return true;
  }();
  (void)installed;
}

int register_temp_file(const std::filesystem::path& path) { return register_path(path, 2); }

int register_temp_dir(const std::filesystem::path& path) { return register_path(path, 3); }

void unregister_temp_file(int slot) {
  if (slot >= 0 && slot < kSlots) g_slots[slot].state.store(0, std::memory_order_release);
}

}  // namespace a3syn
