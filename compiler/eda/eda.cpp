// The subprocess runner and the small file helpers of the EDA drivers: see eda.h.
//
// fork + execvp rather than posix_spawn: the child has to chdir and redirect
// before exec (posix_spawn_file_actions_addchdir_np is a glibc 2.29 extension),
// and between fork and exec the child makes only async-signal-safe calls, so
// fork is safe even if a library started a thread. The child
// reports an exec failure to the parent through a close-on-exec pipe (the
// classic self-pipe trick): the pipe reads EOF when exec succeeded, and the
// child's errno when it did not.
#include "eda/eda.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

namespace gapps::eda {

namespace fs = std::filesystem;

RunResult run(const std::vector<std::string>& argv, const RunOptions& o) {
  RunResult r;
  if (argv.empty()) {
    r.error = "empty command";
    return r;
  }
  const std::string& cwd = o.cwd;
  // -1: inherited. Otherwise the log (stdout, stderr) and /dev/null (stdin).
  int logFd = -1, nullFd = -1;
  if (!o.logPath.empty()) {
    std::string log =
        fs::path(o.logPath).is_absolute() || cwd.empty() ? o.logPath : (fs::path(cwd) / o.logPath).string();
    logFd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
    if (logFd < 0) {
      r.error = "cannot open log file '" + log + "': " + std::strerror(errno);
      return r;
    }
    nullFd = ::open("/dev/null", O_RDONLY | O_CLOEXEC);
  }
  auto closeFds = [&] {
    if (logFd >= 0) ::close(logFd);
    if (nullFd >= 0) ::close(nullFd);
  };
  int errPipe[2];
  if ((logFd >= 0 && nullFd < 0) || ::pipe2(errPipe, O_CLOEXEC) != 0) {
    r.error = std::string("cannot set up the subprocess: ") + std::strerror(errno);
    closeFds();
    return r;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);

  auto t0 = std::chrono::steady_clock::now();
  pid_t pid = ::fork();
  if (pid < 0) {
    r.error = std::string("fork failed: ") + std::strerror(errno);
    closeFds();
    ::close(errPipe[0]);
    ::close(errPipe[1]);
    return r;
  }
  if (pid == 0) {
    // Child: only async-signal-safe calls from here to exec.
    int e = 0;
    if (!cwd.empty() && ::chdir(cwd.c_str()) != 0) e = errno;
    if (!e && logFd >= 0 && (::dup2(nullFd, 0) < 0 || ::dup2(logFd, 1) < 0 || ::dup2(logFd, 2) < 0)) e = errno;
    if (!e) {
      ::execvp(args[0], args.data());
      e = errno;
    }
    ssize_t ignored = ::write(errPipe[1], &e, sizeof e);
    (void)ignored;
    ::_exit(127);
  }
  ::close(errPipe[1]);
  closeFds();
  int childErr = 0;
  ssize_t n;
  do {
    n = ::read(errPipe[0], &childErr, sizeof childErr);
  } while (n < 0 && errno == EINTR);
  ::close(errPipe[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  if (n == static_cast<ssize_t>(sizeof childErr)) {
    r.error = "cannot run '" + argv[0] + "': " + std::strerror(childErr);
    return r;
  }
  r.started = true;
  if (WIFEXITED(status)) {
    r.exitCode = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.signal = WTERMSIG(status);
    r.exitCode = 128 + r.signal;
  }
  return r;
}

bool onPath(const std::string& tool) {
  if (tool.find('/') != std::string::npos) return ::access(tool.c_str(), X_OK) == 0;
  const char* path = std::getenv("PATH");
  std::stringstream ss(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    if (dir.empty()) dir = ".";
    std::string p = dir + "/" + tool;
    struct stat st;
    if (::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0) return true;
  }
  return false;
}

std::string versionLine(const std::vector<std::string>& argv) {
  std::string dir = makeTempDir("gapps-version-");
  if (dir.empty()) return "unknown";
  RunResult r = run(argv, dir, "version.txt");
  std::string text = r.started ? readFile(dir + "/version.txt") : "";
  std::error_code ec;
  fs::remove_all(dir, ec);
  std::stringstream ss(text);
  std::string line;
  while (std::getline(ss, line)) {
    while (!line.empty() && std::isspace(static_cast<unsigned char>(line.back()))) line.pop_back();
    if (!line.empty()) return line;
  }
  return "unknown";
}

std::string makeTempDir(const std::string& prefix) {
  const char* t = std::getenv("TMPDIR");
  std::string tmpl = std::string(t && *t ? t : "/tmp") + "/" + prefix + "XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (!::mkdtemp(buf.data())) return "";
  return std::string(buf.data());
}

std::string readFile(const std::string& path, bool* ok) {
  std::ifstream in(path, std::ios::binary);
  if (ok) *ok = static_cast<bool>(in);
  if (!in) return "";
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  size_t m = v.size() / 2;
  return v.size() % 2 ? v[m] : (v[m - 1] + v[m]) / 2;
}

}  // namespace gapps::eda
