#pragma once
// The one place that runs gnuplot (as a child process; no library is linked). The report
// writes a script and its data files, this adapter runs it and puts the figures in place.
#include <stdexcept>
#include <string>
#include <vector>

namespace creepdem::io {

class GnuplotError : public std::runtime_error {
 public:
  GnuplotError(std::string script, std::string gnuplot_message, const std::string& what)
      : std::runtime_error(what),
        script_(std::move(script)),
        gnuplot_message_(std::move(gnuplot_message)) {}
  [[nodiscard]] const std::string& script() const noexcept { return script_; }
  // gnuplot's stderr (or the reason it could not be started).
  [[nodiscard]] const std::string& gnuplot_message() const noexcept { return gnuplot_message_; }

 private:
  std::string script_;
  std::string gnuplot_message_;
};

struct GnuplotJob {
  std::string dir;                   // gnuplot's working directory; script paths are relative to it
  std::string script_name;           // the script's file name inside `dir`
  std::string script;                // the script text
  std::vector<std::string> outputs;  // files the script writes, relative to `dir`
};

// The string variable the script must append to every output name (`set output
// 'fig.png'.tmp`), so that figures are written to temporaries and renamed into place. The
// line below, first in the script, lets a user rerun it by hand with the final names.
inline constexpr const char* kGnuplotTmpVariable = "tmp";
inline constexpr const char* kGnuplotTmpDefault = "if (!exists(\"tmp\")) tmp = ''";

// Writes the script atomically into job.dir, runs `executable -e "tmp='<suffix>'" script`
// there with stdin and stdout on /dev/null, and after a zero exit status renames every output
// from its temporary into place. Otherwise the temporaries are removed and GnuplotError
// names the script path, the exit status or signal, and carries gnuplot's stderr. An output
// the script did not write is an error too.
void run_gnuplot(const GnuplotJob& job, const std::string& executable = "gnuplot");

// run_gnuplot for a result being staged: appends the script and the outputs to `files` (the
// listing a report prints) once they are in place.
void run_gnuplot_listed(const GnuplotJob& job, std::vector<std::string>& files,
                        const std::string& executable = "gnuplot");

// "pngcairo" if `executable` has that terminal, else "png" (libgd); GnuplotError if neither
// can be set.
[[nodiscard]] std::string png_terminal(const std::string& executable = "gnuplot");

// `s` as a single-quoted gnuplot string (single quotes doubled).
[[nodiscard]] std::string gnuplot_quote(const std::string& s);

}  // namespace creepdem::io
