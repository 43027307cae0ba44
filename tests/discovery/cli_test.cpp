// The discover CLI end to end: on the real Z3 Leine salt test with Burgers as the base the
// report and a well-formed summary.json are produced; bad input exits 1 and leaves an existing
// output untouched.
#include <gtest/gtest.h>

#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

int run(const std::string& cmd) {
  const int rc = std::system((cmd + " > /dev/null 2>&1").c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// Recursive-descent check of RFC 8259 JSON syntax (no values kept).
class JsonChecker {
 public:
  explicit JsonChecker(const std::string& s) : s_(s) {}
  bool ok() {
    ws();
    if (!value()) return false;
    ws();
    return i_ == s_.size();
  }

 private:
  void ws() {
    while (i_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[i_]))) ++i_;
  }
  bool lit(const char* w) {
    const std::string x(w);
    if (s_.compare(i_, x.size(), x) != 0) return false;
    i_ += x.size();
    return true;
  }
  bool string() {
    if (s_[i_] != '"') return false;
    for (++i_; i_ < s_.size(); ++i_) {
      if (s_[i_] == '\\')
        ++i_;
      else if (s_[i_] == '"') {
        ++i_;
        return true;
      } else if (static_cast<unsigned char>(s_[i_]) < 0x20)
        return false;
    }
    return false;
  }
  bool number() {
    const std::size_t b = i_;
    if (s_[i_] == '-') ++i_;
    while (i_ < s_.size() && (std::isdigit(static_cast<unsigned char>(s_[i_])) || s_[i_] == '.' ||
                              s_[i_] == 'e' || s_[i_] == 'E' || s_[i_] == '+' || s_[i_] == '-'))
      ++i_;
    if (i_ == b) return false;
    char* end = nullptr;
    const std::string tok = s_.substr(b, i_ - b);
    std::strtod(tok.c_str(), &end);
    return end == tok.c_str() + tok.size();
  }
  bool value() {
    if (i_ >= s_.size()) return false;
    const char c = s_[i_];
    if (c == '{' || c == '[') {
      const char close = c == '{' ? '}' : ']';
      ++i_;
      ws();
      if (i_ < s_.size() && s_[i_] == close) {
        ++i_;
        return true;
      }
      while (true) {
        ws();
        if (c == '{') {
          if (!string()) return false;
          ws();
          if (s_[i_++] != ':') return false;
          ws();
        }
        if (!value()) return false;
        ws();
        if (i_ < s_.size() && s_[i_] == ',') {
          ++i_;
          continue;
        }
        if (i_ < s_.size() && s_[i_] == close) {
          ++i_;
          return true;
        }
        return false;
      }
    }
    if (c == '"') return string();
    if (lit("true") || lit("false") || lit("null")) return true;
    return number();
  }
  const std::string& s_;
  std::size_t i_ = 0;
};

const std::string kExe = DISCOVERY_DISCOVER_EXE;
const std::string kSrc = CREEPDEM_SOURCE_DIR;

TEST(DiscoveryCli, SaltTestReportAndJson) {
  const fs::path out = fs::temp_directory_path() / ("discover_salt_" + std::to_string(::getpid()));
  fs::remove_all(out);
  // Fewer fit points, resamples and candidates than the documented run keep this CI-fast.
  const int rc = run(kExe + " --mapping " + kSrc + "/studies/lab/z3leine.toml --base burgers" +
                     " --max-fit-points 200 --bootstrap 4 --effects norton arrhenius drift --out " +
                     out.string());
  ASSERT_EQ(rc, 0);
  for (const char* f : {"report.md", "summary.json", "gap.csv", "candidates.csv", "discovery.png",
                        "plots/discovery.dat", "plots/discovery.gp"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const std::string json = slurp(out / "summary.json");
  EXPECT_TRUE(JsonChecker(json).ok());
  for (const char* key : {"\"localisation\"", "\"candidates\"", "\"named_effect\"", "\"gap\"",
                          "\"rmse_before\"", "\"delta_bic\""})
    EXPECT_NE(json.find(key), std::string::npos) << key;
  // Salt has no temperature column: the Arrhenius candidate is reported as not applicable.
  EXPECT_NE(json.find("the record has no temperature"), std::string::npos);
  const std::string md = slurp(out / "report.md");
  EXPECT_NE(md.find("data_processed.csv"), std::string::npos);
  EXPECT_NE(md.find("## Gap before and after"), std::string::npos);
  fs::remove_all(out);
}

TEST(DiscoveryCli, BadInputExitsOneAndKeepsOldOutput) {
  const fs::path dir = fs::temp_directory_path() / ("discover_bad_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "out");
  { std::ofstream(dir / "out" / "keep.txt") << "old"; }
  {
    std::ofstream(dir / "bad.csv") << "time_s,axial_stress_MPa,axial_strain_pct\n0,1,0\n1,nan,0\n";
  }
  EXPECT_EQ(
      run(kExe + " --data " + (dir / "bad.csv").string() + " --out " + (dir / "out").string()), 1);
  EXPECT_EQ(
      run(kExe + " --data " + (dir / "missing.csv").string() + " --out " + (dir / "out").string()),
      1);
  EXPECT_EQ(run(kExe + " --mapping " + kSrc + "/studies/lab/z3leine.toml --base maxwell --out " +
                (dir / "out").string()),
            1);
  // A valid run is refused too: "out" is not a creepdem result (io/output_dir.hpp), and the
  // refusal comes before any fit.
  EXPECT_EQ(run(kExe + " --mapping " + kSrc + "/studies/lab/z3leine.toml --no-plots --out " +
                (dir / "out").string()),
            1);
  EXPECT_EQ(slurp(dir / "out" / "keep.txt"), "old");
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp-"), std::string::npos) << e.path();
  fs::remove_all(dir);
}

}  // namespace
