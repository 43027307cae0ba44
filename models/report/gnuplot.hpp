#pragma once
// The only place that runs gnuplot: as an external process on a script file. PNG through
// pngcairo when this gnuplot has it, else the libgd png terminal.
#include <string>

namespace creepdem::models {

// "pngcairo", "png", or "" when gnuplot is missing or has neither terminal.
[[nodiscard]] std::string gnuplot_png_terminal();
// Runs `gnuplot script` in working_dir (script relative to it); stderr goes to script + ".log".
// Throws SolverError with the log's first lines if gnuplot exits non-zero.
void run_gnuplot(const std::string& script, const std::string& working_dir);

}  // namespace creepdem::models
