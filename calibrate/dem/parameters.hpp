#pragma once
// The one table of the study parameters that calibration and sweeps vary, and of the DEM
// responses a calibration can target. Each parameter entry names its user-facing key (with the
// unit suffix, as in a study file and on the command line), its SI name inside (the
// calibrate::Model parameter), the conversion to SI and how it is applied to a study (a
// study::ParameterOverrides field or a genesis field). The [calibration] reader, the DEM
// models, the calibration report and the sweep all read this table; a name that is not in it
// is an error everywhere, with a message that lists the valid ones.
#include <map>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "calibrate/objective.hpp"
#include "study/study_file.hpp"

namespace creepdem::calibrate::dem {

// Physical range of a parameter's SI value.
enum class Range {
  positive,      // > 0: a modulus or a temperature
  non_negative,  // >= 0: a strength or a ratio
  any,           // a control gap may be negative (an overlap)
};

struct StudyParameter {
  const char* key;        // "cohesion_MPa": TOML key under [calibration.parameters], --parameter
  const char* name;       // "cohesion": SI name inside (calibrate::Model parameter)
  const char* si_unit;    // "Pa" ("" dimensionless)
  const char* user_unit;  // "MPa": the unit of `key`, used in reports ("" dimensionless)
  double to_si;           // user value * to_si = SI value
  Range range;
  bool ucs;           // the UCS model (calibrate's DemUcsModel, sweep --test ucs) takes it
  const char* field;  // what it sets in a study, for messages and docs
  void (*apply)(study::Study& s, double si);
  double (*value)(const study::Study& s);  // the SI value the study runs with
};

// Order: as listed to users (messages, --help).
[[nodiscard]] std::span<const StudyParameter> study_parameters();
[[nodiscard]] const StudyParameter* find_parameter_by_key(std::string_view key);
[[nodiscard]] const StudyParameter* find_parameter_by_name(std::string_view name);
// "effective_modulus_GPa, cohesion_MPa, ...": the keys, of the UCS model's only if `ucs_only`.
[[nodiscard]] std::string parameter_keys(bool ucs_only = false);

// The study with SI values applied by SI name. An unknown name (or one the UCS model does not
// take, with `ucs_only`) throws calibrate::InputError naming it and listing the valid names.
// The values are applied in the map's order; target_lm_to_fj_ratio and control_gap replace
// each other (the later one wins).
[[nodiscard]] study::Study apply_parameters(study::Study s, const std::map<std::string, double>& si,
                                            bool ucs_only = false);
// The Model's parameter declarations (SI name, SI unit, physical range).
[[nodiscard]] std::vector<ParameterInfo> parameter_infos(bool ucs_only);

// A DEM response a calibration may target (a response of DemUcsModel).
struct StudyResponse {
  const char* key;   // "peak_stress_MPa": TOML key under [calibration.targets]
  const char* name;  // "peak_stress": SI name inside
  const char* si_unit;
  const char* user_unit;
  double to_si;
  bool percent_band;  // has a [calibration.tolerances] <name>_percent key
};
[[nodiscard]] std::span<const StudyResponse> study_responses();
[[nodiscard]] const StudyResponse* find_response_by_key(std::string_view key);

// Report unit of an SI parameter or response name: label and factor (SI value * factor =
// report value); {"", 1} for a name in neither table.
struct ReportUnit {
  const char* label;
  double factor;
};
[[nodiscard]] ReportUnit report_unit(std::string_view name);

}  // namespace creepdem::calibrate::dem
