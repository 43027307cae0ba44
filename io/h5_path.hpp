#pragma once
// Key and group path rules of the archive writer and reader (internal to io/).
#include <algorithm>
#include <optional>
#include <string>
#include <string_view>

namespace creepdem::io::detail {

// Why `key` cannot name an HDF5 object below a group, or nullopt if it can. '.' and '..' are
// refused because they would read back under a different key.
inline std::optional<std::string> path_problem(std::string_view key) {
  if (key.empty()) return "empty path";
  if (key.find('\0') != std::string_view::npos) return "contains a NUL byte";
  if (key.front() == '/') return "must not start with '/'";
  if (key.back() == '/') return "must not end with '/'";
  std::size_t pos = 0;
  while (pos <= key.size()) {
    const std::size_t end = std::min(key.find('/', pos), key.size());
    const std::string_view part = key.substr(pos, end - pos);
    if (part.empty()) return "contains an empty component ('//')";
    if (part == "." || part == "..") return "contains a '.' or '..' component";
    pos = end + 1;
  }
  return std::nullopt;
}

// Group names may be written "/a/b", "a/b" or "/a/b/"; "" and "/" mean the root.
inline std::string_view group_body(std::string_view group) {
  if (!group.empty() && group.front() == '/') group.remove_prefix(1);
  if (!group.empty() && group.back() == '/') group.remove_suffix(1);
  return group;
}

inline std::optional<std::string> group_problem(std::string_view group) {
  const std::string_view body = group_body(group);
  if (body.empty()) return std::nullopt;
  return path_problem(body);
}

// Canonical absolute form: "/" or "/a/b".
inline std::string normalize_group(std::string_view group) {
  std::string out(1, '/');
  out.append(group_body(group));
  return out;
}

// Whether absolute group `outer` is `inner` or one of its ancestors.
inline bool contains(const std::string& outer, const std::string& inner) {
  if (outer == "/" || outer == inner) return true;
  return inner.size() > outer.size() && inner.compare(0, outer.size(), outer) == 0 &&
         inner[outer.size()] == '/';
}

}  // namespace creepdem::io::detail
