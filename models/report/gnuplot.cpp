#include "models/report/gnuplot.hpp"

#include <array>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <sstream>

#include "models/errors.hpp"

namespace creepdem::models {

namespace {
// Single-quote a path for /bin/sh.
std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += (c == '\'') ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}
struct PipeCloser {
  void operator()(FILE* f) const { pclose(f); }
};
}  // namespace

std::string gnuplot_png_terminal() {
  std::unique_ptr<FILE, PipeCloser> p(popen("gnuplot -e 'set terminal' 2>&1", "r"));
  if (!p) return "";
  std::string out;
  std::array<char, 512> buf{};
  while (std::fgets(buf.data(), static_cast<int>(buf.size()), p.get())) out += buf.data();
  if (out.find("pngcairo") != std::string::npos) return "pngcairo";
  std::istringstream in(out);
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream w(line);
    std::string first;
    w >> first;
    if (first == "png") return "png";
  }
  return "";
}

void run_gnuplot(const std::string& script_path, const std::string& working_dir) {
  const std::string log = working_dir + "/" + script_path + ".log";
  const std::string cmd = "cd " + shell_quote(working_dir) + " && gnuplot " +
                          shell_quote(script_path) + " 2> " + shell_quote(log);
  const int rc = std::system(cmd.c_str());
  if (rc != 0) {
    std::ifstream in(log);
    std::string text, line;
    for (int i = 0; i < 5 && std::getline(in, line); ++i) text += "\n  " + line;
    throw SolverError("gnuplot failed on " + script_path + " (exit " + std::to_string(rc) + ")" +
                      text);
  }
}

}  // namespace creepdem::models
