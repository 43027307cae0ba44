#include "io/output_dir.hpp"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <system_error>

#include "io/atomic_file.hpp"

namespace fs = std::filesystem;

namespace creepdem::io {

namespace {

[[noreturn]] void throw_errno(const fs::path& path, const std::string& what, int err) {
  throw OutputError(path.string() + ": " + what + ": " + std::strerror(err));
}

void write_all(int fd, const fs::path& path, const std::string& text) {
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw_errno(path, "write", errno);
    }
    done += static_cast<std::size_t>(n);
  }
}

}  // namespace

fs::path normalize_output_path(const std::string& arg, const std::string& flag) {
  if (arg.empty()) throw OutputError(flag + ": the output path is empty");
  fs::path p = fs::absolute(fs::path(arg)).lexically_normal();
  // lexically_normal keeps a trailing separator ("DIR/", "." -> ".../"); drop it so that the
  // last component is the directory's own name.
  while (p.has_relative_path() && p.filename().empty()) p = p.parent_path();
  if (!p.has_relative_path()) throw OutputError(flag + " '" + arg + "' names the file-system root");
  return p;
}

std::string replace_refusal(const fs::path& dir) {
  std::error_code ec;
  const fs::file_status st = fs::symlink_status(dir, ec);
  if (ec || !fs::exists(st)) return {};
  if (fs::is_symlink(st)) return "is a symbolic link";
  if (fs::is_regular_file(st)) return "is an existing file";
  if (!fs::is_directory(st)) return "exists and is not a directory";
  if (fs::exists(dir / kResultMarker, ec)) return {};
  if (fs::is_empty(dir, ec) && !ec) return {};
  return "is a directory that does not hold a creepdem result (no " + std::string(kResultMarker) +
         ")";
}

void check_replaceable(const fs::path& dir, bool force, const std::string& flag) {
  if (force) return;
  const std::string why = replace_refusal(dir);
  if (why.empty()) return;
  throw OutputError(flag + " " + dir.string() + " " + why +
                    " and would be replaced; choose another directory or pass --force");
}

void write_result_marker(const fs::path& dir, const std::string& program) {
  try {
    write_file_atomic((dir / kResultMarker).string(),
                      "creepdem result directory written by " + program +
                          "; a later run may replace this directory\n");
  } catch (const FileWriteError& e) {
    throw OutputError(e.what());
  }
}

void write_result_file(const fs::path& staged, const std::string& name, const std::string& text,
                       std::vector<std::string>& files) {
  try {
    write_file_atomic((staged / name).string(), text);
  } catch (const FileWriteError& e) {
    throw OutputError(e.what());
  }
  files.push_back(name);
}

void publish_result_dir(const fs::path& staged, const fs::path& dir, const std::string& program) {
  write_result_marker(staged, program);
  const fs::path old = dir.string() + ".old-" + std::to_string(::getpid());
  std::error_code ec;
  fs::remove_all(old, ec);
  const bool had_old = fs::exists(fs::symlink_status(dir, ec));
  if (had_old) {
    fs::rename(dir, old, ec);
    if (ec)
      throw OutputError(dir.string() + ": move the previous result aside to " + old.string() +
                        ": " + ec.message());
  }
  fs::rename(staged, dir, ec);
  if (ec) {
    std::error_code ignored;
    if (had_old) fs::rename(old, dir, ignored);
    throw OutputError(dir.string() + ": rename the new result " + staged.string() +
                      " into place: " + ec.message());
  }
  if (had_old) fs::remove_all(old, ec);  // the new result is in place; a leftover is harmless
  // Makes the renames durable (best effort: the renames are already atomic for every reader).
  const int fd = ::open(dir.parent_path().c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    (void)::fsync(fd);
    ::close(fd);
  }
}

OutputLock::OutputLock(const fs::path& out, const std::string& flag)
    : file_(normalize_output_path(out.string(), flag).string() + ".lock") {
  const fs::path dir = normalize_output_path(out.string(), flag);
  std::error_code ec;
  fs::create_directories(dir.parent_path(), ec);
  for (int attempt = 0; attempt < 100; ++attempt) {
    const int fd = ::open(file_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd < 0) throw_errno(file_, "create lock file", errno);
    if (::flock(fd, LOCK_EX | LOCK_NB) != 0) {
      const int err = errno;
      char buf[32] = {0};
      const ssize_t n = ::pread(fd, buf, sizeof buf - 1, 0);
      ::close(fd);
      if (err != EWOULDBLOCK) throw_errno(file_, "lock", err);
      std::string holder = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "";
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw OutputError(flag + " " + dir.string() + " is in use by another run" +
                        (holder.empty() ? "" : " (pid " + holder + ")") + ", which holds " +
                        file_.string() + "; wait for it to finish or choose another output");
    }
    // The holder before us may have removed the file after we opened it: the lock is ours only
    // if the path still names the file we locked.
    struct stat a {
    }, b{};
    if (::fstat(fd, &a) == 0 && ::stat(file_.c_str(), &b) == 0 && a.st_dev == b.st_dev &&
        a.st_ino == b.st_ino) {
      const std::string pid = std::to_string(::getpid()) + "\n";
      if (::ftruncate(fd, 0) == 0) {
        try {
          write_all(fd, file_, pid);
        } catch (const OutputError&) {
          // The pid is only for the message of a refused second run; the lock itself holds.
        }
      }
      fd_ = fd;
      return;
    }
    ::close(fd);
  }
  throw OutputError(file_.string() + ": could not take the lock (the file keeps being replaced)");
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  // Unlink while still holding the lock; a process that opened the old file sees it is gone.
  ::unlink(file_.c_str());
  ::close(fd_);
}

}  // namespace creepdem::io
