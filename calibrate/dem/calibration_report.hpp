#pragma once
// The report of a DEM calibration (the `calibrate` program's calibration.md and
// calibration.json): lab vs DEM per target (seed Table 5 analogue), the calibrated
// micro-parameters (seed Table 4 analogue), seed-to-seed noise, roughness, identifiability and
// the optimiser's notes, with the study's provenance.
#include <string>

#include "calibrate/calibration.hpp"
#include "calibrate/dem/calibration_file.hpp"
#include "study/study_file.hpp"

namespace creepdem::calibrate::dem {

// calibration.md. `wall_seconds`: wall time of this invocation so far; `started`: its UTC
// start (study::utc_now()).
[[nodiscard]] std::string calibration_markdown(const study::Study& study,
                                               const CalibrationFile& file,
                                               const CalibrationResult& result, double wall_seconds,
                                               const std::string& started);

// calibration.json: parameters, targets with residuals, roughness and the study text.
[[nodiscard]] std::string calibration_json(const study::Study& study,
                                           const CalibrationResult& result, double wall_seconds);

}  // namespace creepdem::calibrate::dem
