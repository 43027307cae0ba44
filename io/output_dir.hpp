#pragma once
// Safe result directories for every CLI that takes --out DIR (creep, calibrate, sweep,
// compare, discover): the path is normalised before any work, DIR is replaced only when it is
// absent, empty or a previous creepdem result (it holds kResultMarker), a lock keeps two runs
// off one DIR, and a finished result is swapped in by rename so that DIR always holds the old
// result or the complete new one. Rules and their tests: docs/robustness.md.
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

namespace creepdem::io {

// Refusals of an output path (the CLIs report them and exit non-zero before any work).
class OutputError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Written into every result directory; its presence is what lets a later run replace it.
inline constexpr const char* kResultMarker = ".creepdem-result";

// Absolute, lexically normal, without a trailing separator: "DIR/", "DIR/." and "." name the
// directory itself, so that siblings such as "DIR.partial" and "DIR.lock" lie beside it and not
// inside it. Throws OutputError for an empty argument or the file-system root. `flag` names the
// option in messages.
[[nodiscard]] std::filesystem::path normalize_output_path(const std::string& arg,
                                                          const std::string& flag = "--out");

// Empty if `dir` may be replaced by a new result: it does not exist, is an empty directory or a
// directory holding kResultMarker. Otherwise why not ("is a regular file", "is a directory
// that does not hold a creepdem result").
[[nodiscard]] std::string replace_refusal(const std::filesystem::path& dir);

// Throws OutputError ("<flag> DIR is ...; choose another directory or pass --force") when
// replace_refusal is not empty and `force` is false.
void check_replaceable(const std::filesystem::path& dir, bool force,
                       const std::string& flag = "--out");

// Writes kResultMarker (naming the program) into `dir`, atomically.
void write_result_marker(const std::filesystem::path& dir, const std::string& program);

// Writes `staged`/`name` (name relative, its folder existing) atomically and appends `name` to
// `files`, the listing a report prints. Throws OutputError naming the file and the failure.
void write_result_file(const std::filesystem::path& staged, const std::string& name,
                       const std::string& text, std::vector<std::string>& files);

// Moves the complete result directory `staged` (same file system) to `dir`: writes the marker
// into `staged`, renames a previous `dir` to "<dir>.old-<pid>", renames `staged` to `dir` and
// only then removes the old one. Whatever fails, `dir` holds the old or the new result.
void publish_result_dir(const std::filesystem::path& staged, const std::filesystem::path& dir,
                        const std::string& program);

// An exclusive flock(2) on "<dir>.lock" for the object's lifetime, taken without waiting: a
// second run on the same output is refused with OutputError naming the holder's pid. The lock
// file is removed when released; a waiter that locked the removed file retries on the new one,
// so two holders never coexist.
class OutputLock {
 public:
  // `out` is normalised first (normalize_output_path), so "DIR/" and "DIR" share one lock.
  explicit OutputLock(const std::filesystem::path& out, const std::string& flag = "--out");
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }

 private:
  std::filesystem::path file_;
  int fd_ = -1;
};

}  // namespace creepdem::io
