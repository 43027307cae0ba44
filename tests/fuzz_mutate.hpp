#pragma once
// Deterministic mutations of a text input for the reader fuzz tests: byte flips, deleted,
// duplicated and swapped lines, a number replaced by an extreme or non-finite token, cut
// files. std::mt19937_64's output is fixed by the standard, so a seed names the same inputs on
// every platform.
#include <cstdint>
#include <random>
#include <string>
#include <vector>

namespace creepdem::testing {

inline std::vector<std::string> split_lines(const std::string& t) {
  std::vector<std::string> lines;
  std::size_t p = 0;
  while (p <= t.size()) {
    const std::size_t q = t.find('\n', p);
    lines.push_back(t.substr(p, q == std::string::npos ? std::string::npos : q - p));
    if (q == std::string::npos) break;
    p = q + 1;
  }
  return lines;
}

inline std::string join_lines(const std::vector<std::string>& lines) {
  std::string t;
  for (std::size_t k = 0; k < lines.size(); ++k) t += (k ? "\n" : "") + lines[k];
  return t;
}

inline std::string mutate(const std::string& seed, std::mt19937_64& rng) {
  static const char* const kTokens[] = {"nan",
                                        "inf",
                                        "-inf",
                                        "1e308",
                                        "-1e308",
                                        "1e-308",
                                        "0",
                                        "-0",
                                        "-1",
                                        "9223372036854775807",
                                        "-9223372036854775808",
                                        "1e300",
                                        "\"x\"",
                                        "[]",
                                        "{}",
                                        "true",
                                        "2.5",
                                        "0x7fffffff",
                                        "1e999"};
  std::string t = seed;
  if (t.empty()) return t;
  switch (rng() % 7) {
    case 0: {  // one byte
      const std::size_t at = rng() % t.size();
      t[at] = static_cast<char>(t[at] ^ static_cast<char>(1 + rng() % 255));
      break;
    }
    case 1: {  // a number (or any value after '=') replaced by a token
      auto lines = split_lines(t);
      for (int tries = 0; tries < 20; ++tries) {
        auto& l = lines[rng() % lines.size()];
        const auto eq = l.find('=');
        if (eq == std::string::npos) continue;
        const auto hash = l.find('#', eq);
        l = l.substr(0, eq + 1) + " " + kTokens[rng() % (sizeof kTokens / sizeof *kTokens)] +
            (hash == std::string::npos ? "" : "  " + l.substr(hash));
        break;
      }
      t = join_lines(lines);
      break;
    }
    case 2: {  // a line deleted
      auto lines = split_lines(t);
      lines.erase(lines.begin() + static_cast<long>(rng() % lines.size()));
      t = join_lines(lines);
      break;
    }
    case 3: {  // a line duplicated (duplicate keys, repeated tables)
      auto lines = split_lines(t);
      const std::size_t k = rng() % lines.size();
      lines.insert(lines.begin() + static_cast<long>(k), lines[k]);
      t = join_lines(lines);
      break;
    }
    case 4: {  // two lines swapped (keys moved between tables)
      auto lines = split_lines(t);
      std::swap(lines[rng() % lines.size()], lines[rng() % lines.size()]);
      t = join_lines(lines);
      break;
    }
    case 5:  // cut
      t.resize(rng() % t.size());
      break;
    case 6: {  // a run of random bytes
      const std::size_t at = rng() % t.size();
      for (std::size_t k = at; k < std::min(t.size(), at + 1 + rng() % 8); ++k)
        t[k] = static_cast<char>(rng());
      break;
    }
  }
  return t;
}

}  // namespace creepdem::testing
