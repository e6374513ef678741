// Atomic output: see output.h.
//
// Two phases, so that nothing a reader can see is ever partial:
//   1. write: each file's content goes to an unnamed file in its target
//      directory (Linux O_TMPFILE), written in full and fsync'ed. An unnamed file
//      has no name to leave behind: a run killed here, even by SIGKILL, leaves
//      the directory as it was. Where O_TMPFILE is not supported (some file
//      systems), a named temporary `PATH.tmp.PID.N` is used instead, and a
//      SIGINT/SIGTERM/SIGHUP handler removes it before the process dies.
//   2. commit, with SIGINT/SIGTERM/SIGHUP blocked: each unnamed file is linked
//      under its temporary name and renamed over its target (rename(2) replaces
//      atomically). A SIGKILL in the microseconds of this phase can leave one
//      complete temporary, or the first files renamed and not the rest.
// Cost: one write and one fsync per file; the content is copied once, by write(2).
#include "support/output.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>

namespace gapps {

namespace fs = std::filesystem;

namespace {

// Named temporaries the signal handler must remove. A fixed table of fixed-size
// strings, because a signal handler may only read memory, not allocate; beyond
// kMaxTemps (more named temporaries than any command writes at once) a
// temporary is still removed on an ordinary failure, just not on a signal.
constexpr int kMaxTemps = 16;
constexpr size_t kMaxPath = 4096;
char gTemps[kMaxTemps][kMaxPath];
volatile sig_atomic_t gTempCount = 0;
const int kSignals[] = {SIGINT, SIGTERM, SIGHUP};

extern "C" void removeTempsAndDie(int sig) {
  for (int i = 0; i < gTempCount; ++i) unlink(gTemps[i]);
  signal(sig, SIG_DFL);
  raise(sig);  // delivered when the handler returns: the process ends by the signal, as it would have
}

void installHandlers() {
  static bool installed = false;
  if (installed) return;
  installed = true;
  for (int sig : kSignals) {
    struct sigaction old {};
    sigaction(sig, nullptr, &old);
    if (old.sa_handler != SIG_DFL) continue;  // ignored (nohup) or the program's own: left alone
    struct sigaction sa {};
    sa.sa_handler = removeTempsAndDie;
    sigemptyset(&sa.sa_mask);
    sigaction(sig, &sa, nullptr);
  }
}

bool registerTemp(const std::string& path) {
  if (gTempCount >= kMaxTemps || path.size() >= kMaxPath) return false;
  std::memcpy(gTemps[gTempCount], path.c_str(), path.size() + 1);
  gTempCount = gTempCount + 1;  // published after the string is complete
  return true;
}

// Blocks the signals the handler covers, for the commit phase; restores on exit.
class SignalBlock {
public:
  SignalBlock() {
    sigset_t s;
    sigemptyset(&s);
    for (int sig : kSignals) sigaddset(&s, sig);
    sigprocmask(SIG_BLOCK, &s, &old_);
  }
  ~SignalBlock() { sigprocmask(SIG_SETMASK, &old_, nullptr); }
  SignalBlock(const SignalBlock&) = delete;
  SignalBlock& operator=(const SignalBlock&) = delete;

private:
  sigset_t old_;
};

struct Pending {
  int fd = -1;
  bool unnamed = false;  // O_TMPFILE: no name until committed
  std::string temp;      // the temporary name (named at once, or when linked)
  std::string target;
};

std::string sysError(const char* what, const std::string& path) {
  return fmt::format("cannot {} '{}': {}", what, path, std::strerror(errno));
}

bool writeAll(int fd, const std::string& s) {
  const char* p = s.data();
  size_t left = s.size();
  while (left > 0) {
    ssize_t n = write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    p += n;
    left -= static_cast<size_t>(n);
  }
  return fsync(fd) == 0 || errno == EINVAL;  // EINVAL: a file that cannot be synced (a pipe, /dev/null)
}

std::string tempName(const std::string& target) {
  static unsigned counter = 0;
  return fmt::format("{}.tmp.{}.{}", target, static_cast<long>(getpid()), counter++);
}

}  // namespace

std::string writeFilesAtomically(const std::vector<OutputFile>& files) {
  installHandlers();
  std::vector<Pending> pend;
  const sig_atomic_t tempBase = gTempCount;
  auto cleanup = [&] {
    for (Pending& p : pend) {
      if (p.fd >= 0) close(p.fd);
      if (!p.temp.empty()) unlink(p.temp.c_str());
    }
    gTempCount = tempBase;
  };

  // Phase 1: write every file's content where no one can see it.
  for (const OutputFile& f : files) {
    fs::path path(f.path);
    fs::path dir = path.has_parent_path() ? path.parent_path() : fs::path(".");
    std::error_code ec;
    fs::create_directories(dir, ec);
    if (ec) {
      cleanup();
      return fmt::format("cannot create directory '{}': {}", dir.string(), ec.message());
    }
    // A target rename(2) cannot replace, found before anything is renamed: a
    // failure in the commit phase would leave the first files new, the rest old.
    if (fs::is_directory(path, ec)) {
      cleanup();
      return fmt::format("cannot write '{}': it is a directory", f.path);
    }
    Pending p;
    p.target = f.path;
#ifdef O_TMPFILE
    p.fd = open(dir.c_str(), O_TMPFILE | O_WRONLY | O_CLOEXEC, 0666);
    p.unnamed = p.fd >= 0;
#endif
    if (p.fd < 0) {
      p.temp = tempName(f.path);
      p.fd = open(p.temp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
      if (p.fd < 0) {
        std::string err = sysError("write", f.path);  // the user's name: the temporary is ours
        p.temp.clear();
        cleanup();
        return err;
      }
      registerTemp(p.temp);
    }
    pend.push_back(p);
    if (!writeAll(p.fd, f.content)) {
      std::string err = sysError("write", f.path);
      cleanup();
      return err;
    }
  }

  // Phase 2: give each file its name and rename it into place.
  SignalBlock block;
  for (size_t i = 0; i < pend.size(); ++i) {
    Pending& p = pend[i];
    if (!p.unnamed) continue;
    p.temp = tempName(p.target);
    std::string self = fmt::format("/proc/self/fd/{}", p.fd);
    if (linkat(AT_FDCWD, self.c_str(), AT_FDCWD, p.temp.c_str(), AT_SYMLINK_FOLLOW) == 0) continue;
    // No /proc to link through: write the content again, under the temporary name.
    int fd = open(p.temp.c_str(), O_CREAT | O_EXCL | O_WRONLY | O_CLOEXEC, 0666);
    if (fd < 0 || !writeAll(fd, files[i].content)) {
      std::string err = sysError("write", p.temp);
      if (fd < 0) p.temp.clear();
      if (fd >= 0) close(fd);
      cleanup();
      return err;
    }
    close(fd);
  }
  for (size_t i = 0; i < pend.size(); ++i) {
    if (std::rename(pend[i].temp.c_str(), pend[i].target.c_str()) != 0) {
      std::string err = fmt::format("cannot rename '{}' to '{}': {}", pend[i].temp, pend[i].target,
                                    std::strerror(errno));
      for (size_t k = 0; k < i; ++k) pend[k].temp.clear();  // already in place
      cleanup();
      return err;
    }
  }
  for (Pending& p : pend) {
    close(p.fd);
    p.fd = -1;
    p.temp.clear();
  }
  gTempCount = tempBase;
  return "";
}

}  // namespace gapps
