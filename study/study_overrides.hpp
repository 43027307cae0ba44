#pragma once
// Changing keys of a study as if its TOML file had been edited: the value is set in the
// study's text and the whole text is read and validated again by parse_study, so an override
// meets exactly the checks (and unit conversions) of a file. Used by the Python module.
#include <cstdint>
#include <string>
#include <variant>
#include <vector>

#include "study/study_file.hpp"

namespace creepdem::study {

// key: dotted TOML path with the unit suffix of the file ("contacts.flat_joint.cohesion_MPa");
// an array-of-tables element by index ("test.stage[1].stress_MPa"). Missing tables are made.
struct StudySetting {
  std::string key;
  std::variant<bool, std::int64_t, double, std::string> value;
};

// The study with every setting applied, re-read from the edited text (Study::text is that
// text; line numbers in errors refer to it). Throws StudyError for a key that cannot be set
// (malformed, indexing a non-array, index out of range, a path through a value) and every
// violation parse_study finds in the result.
[[nodiscard]] Study with_settings(const Study& study, const std::vector<StudySetting>& settings);

}  // namespace creepdem::study
