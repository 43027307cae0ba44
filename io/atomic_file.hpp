#pragma once
// The one atomic file writer: every final file creepdem writes outside HDF5's own calls goes
// through here, so a reader (or a crash, or a full disk) never sees a half-written file.
#include <stdexcept>
#include <string>
#include <string_view>

namespace creepdem::io {

// A failed write: `path` is the target the caller named, `operation` what failed (with the
// temporary's name), `reason` the system's message.
class FileWriteError : public std::runtime_error {
 public:
  FileWriteError(std::string path, std::string operation, std::string reason);
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] const std::string& operation() const noexcept { return operation_; }
  [[nodiscard]] const std::string& reason() const noexcept { return reason_; }

 private:
  std::string path_, operation_, reason_;
};

// Writes `bytes` to "<path>.tmp-<pid>", fsyncs it, renames it over `path` and fsyncs the parent
// directory (best effort: the rename is already atomic for every reader). On any failure the
// temporary is removed, `path` is untouched and FileWriteError is thrown.
void write_file_atomic(const std::string& path, std::string_view bytes);

}  // namespace creepdem::io
