#include "io/gnuplot.hpp"

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <system_error>

#include "io/atomic_file.hpp"

extern char** environ;

namespace creepdem::io {

namespace {

struct ProcessResult {
  bool started = false;
  std::string start_error;  // why it could not be started
  int status = 0;           // waitpid status
  std::string stderr_text;
};

// Owns a file descriptor so every early return closes it.
class Fd {
 public:
  explicit Fd(int fd = -1) : fd_(fd) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { reset(); }
  void reset() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }
  [[nodiscard]] int get() const { return fd_; }

 private:
  int fd_;
};

class SpawnActions {
 public:
  SpawnActions() { ok_ = ::posix_spawn_file_actions_init(&a_) == 0; }
  SpawnActions(const SpawnActions&) = delete;
  SpawnActions& operator=(const SpawnActions&) = delete;
  ~SpawnActions() {
    if (ok_) ::posix_spawn_file_actions_destroy(&a_);
  }
  [[nodiscard]] bool ok() const { return ok_; }
  posix_spawn_file_actions_t* get() { return &a_; }

 private:
  posix_spawn_file_actions_t a_{};
  bool ok_ = false;
};

// Runs argv[0] (searched in PATH) in `dir`, stderr captured; stdin and stdout on /dev/null.
ProcessResult run_process(const std::vector<std::string>& argv, const std::string& dir) {
  ProcessResult res;
  int p[2];
  if (::pipe2(p, O_CLOEXEC) != 0) {
    res.start_error = std::string("pipe: ") + std::strerror(errno);
    return res;
  }
  Fd read_end(p[0]), write_end(p[1]);
  SpawnActions actions;
  if (!actions.ok() || ::posix_spawn_file_actions_addchdir_np(actions.get(), dir.c_str()) != 0 ||
      ::posix_spawn_file_actions_addopen(actions.get(), 0, "/dev/null", O_RDONLY, 0) != 0 ||
      ::posix_spawn_file_actions_addopen(actions.get(), 1, "/dev/null", O_WRONLY, 0) != 0 ||
      ::posix_spawn_file_actions_adddup2(actions.get(), write_end.get(), 2) != 0) {
    res.start_error = "cannot prepare the child process";
    return res;
  }
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  pid_t pid = 0;
  const int rc = ::posix_spawnp(&pid, args[0], actions.get(), nullptr, args.data(), environ);
  write_end.reset();  // so the read below sees EOF when the child exits
  if (rc != 0) {
    res.start_error = "cannot start '" + argv[0] + "' in '" + dir + "': " + std::strerror(rc);
    return res;
  }
  res.started = true;
  char buf[4096];
  for (;;) {
    const ssize_t n = ::read(read_end.get(), buf, sizeof buf);
    if (n > 0) {
      res.stderr_text.append(buf, static_cast<std::size_t>(n));
    } else if (n == 0 || errno != EINTR) {
      break;
    }
  }
  while (::waitpid(pid, &res.status, 0) < 0 && errno == EINTR) {}
  return res;
}

std::string describe_status(int status) {
  if (WIFEXITED(status)) return "exit status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "killed by signal " + std::to_string(WTERMSIG(status));
  return "abnormal termination";
}

bool succeeded(const ProcessResult& r) {
  return r.started && WIFEXITED(r.status) && WEXITSTATUS(r.status) == 0;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\n' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::string gnuplot_quote(const std::string& s) {
  std::string out = "'";
  for (char c : s) {
    out += c;
    if (c == '\'') out += '\'';
  }
  return out + "'";
}

void run_gnuplot(const GnuplotJob& job, const std::string& executable) {
  namespace fs = std::filesystem;
  const fs::path dir(job.dir);
  const std::string script_path = (dir / job.script_name).string();
  write_file_atomic(script_path, job.script);

  const std::string suffix = ".tmp-" + std::to_string(::getpid());
  const auto remove_temporaries = [&] {
    std::error_code ec;
    for (const std::string& o : job.outputs) fs::remove(dir / (o + suffix), ec);
  };
  const ProcessResult r =
      run_process({executable, "-e", std::string(kGnuplotTmpVariable) + "=" + gnuplot_quote(suffix),
                   job.script_name},
                  job.dir);
  if (!succeeded(r)) {
    remove_temporaries();
    const std::string message = r.started ? trimmed(r.stderr_text) : r.start_error;
    throw GnuplotError(script_path, message,
                       "gnuplot script '" + script_path + "' failed (" +
                           (r.started ? describe_status(r.status) : std::string("not started")) +
                           "): " + message);
  }
  for (const std::string& o : job.outputs) {
    std::error_code ec;
    fs::rename(dir / (o + suffix), dir / o, ec);
    if (ec) {
      remove_temporaries();
      const std::string message = trimmed(r.stderr_text);
      throw GnuplotError(script_path, message,
                         "gnuplot script '" + script_path + "' did not produce '" + o + "' (" +
                             ec.message() + ")" + (message.empty() ? "" : ": " + message));
    }
  }
}

void run_gnuplot_listed(const GnuplotJob& job, std::vector<std::string>& files,
                        const std::string& executable) {
  run_gnuplot(job, executable);
  files.push_back(job.script_name);
  files.insert(files.end(), job.outputs.begin(), job.outputs.end());
}

std::string png_terminal(const std::string& executable) {
  std::string messages;
  for (const char* terminal : {"pngcairo", "png"}) {
    const ProcessResult r =
        run_process({executable, "-e", std::string("set terminal ") + terminal}, ".");
    if (succeeded(r)) return terminal;
    messages +=
        std::string(terminal) + ": " + (r.started ? trimmed(r.stderr_text) : r.start_error) + "; ";
  }
  throw GnuplotError("", messages, "gnuplot '" + executable + "' has no PNG terminal: " + messages);
}

}  // namespace creepdem::io
