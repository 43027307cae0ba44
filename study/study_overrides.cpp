// toml++ adapter of the overrides (study_file.cpp reads the result).
#include "study/study_overrides.hpp"

#include <filesystem>
#include <sstream>

#include <toml++/toml.h>

namespace creepdem::study {

namespace {

struct Component {
  std::string name;
  long index = -1;  // >= 0: element of an array of tables
};

std::vector<Component> split_key(const std::string& key, std::vector<std::string>& errors) {
  std::vector<Component> out;
  std::size_t start = 0;
  while (start <= key.size()) {
    const std::size_t dot = key.find('.', start);
    std::string part =
        key.substr(start, dot == std::string::npos ? std::string::npos : dot - start);
    Component c;
    if (const auto open = part.find('['); open != std::string::npos) {
      const auto close = part.find(']', open);
      const std::string digits =
          part.substr(open + 1, close == std::string::npos ? 0 : close - open - 1);
      if (close != part.size() - 1 || digits.empty() ||
          digits.find_first_not_of("0123456789") != std::string::npos) {
        errors.push_back("'" + key + "': malformed index in '" + part +
                         "' (expected name[N], N >= 0)");
        return {};
      }
      c.index = std::stol(digits);
      part = part.substr(0, open);
    }
    if (part.empty()) {
      errors.push_back("'" + key + "': empty key component");
      return {};
    }
    c.name = part;
    out.push_back(c);
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  return out;
}

void assign(toml::table& root, const StudySetting& s, std::vector<std::string>& errors) {
  const auto path = split_key(s.key, errors);
  if (path.empty()) return;
  toml::table* t = &root;
  for (std::size_t k = 0; k + 1 < path.size(); ++k) {
    const Component& c = path[k];
    toml::node* n = t->get(c.name);
    if (c.index >= 0) {
      toml::array* a = n ? n->as_array() : nullptr;
      if (!a || !a->is_array_of_tables()) {
        errors.push_back("'" + s.key + "': '" + c.name + "' is not an array of tables");
        return;
      }
      if (static_cast<std::size_t>(c.index) >= a->size()) {
        errors.push_back("'" + s.key + "': index " + std::to_string(c.index) + " out of range (" +
                         c.name + " has " + std::to_string(a->size()) + " elements)");
        return;
      }
      t = a->get(static_cast<std::size_t>(c.index))->as_table();
      continue;
    }
    if (!n) n = t->insert(c.name, toml::table{}).first->second.as_table();
    if (!n->is_table()) {
      errors.push_back("'" + s.key + "': '" + c.name + "' holds a value, not a table");
      return;
    }
    t = n->as_table();
  }
  const Component& last = path.back();
  if (last.index >= 0) {
    errors.push_back("'" + s.key + "': the last component cannot be indexed");
    return;
  }
  if (const toml::node* old = t->get(last.name); old && (old->is_table() || old->is_array())) {
    errors.push_back("'" + s.key + "': holds a table or array, not a value");
    return;
  }
  std::visit([&](const auto& v) { t->insert_or_assign(last.name, v); }, s.value);
}

}  // namespace

Study with_settings(const Study& study, const std::vector<StudySetting>& settings) {
  toml::table doc;
  try {
    doc = toml::parse(study.text, study.path);
  } catch (const toml::parse_error& e) {
    throw StudyError(study.path, {study.path + ": TOML syntax: " + std::string(e.description())});
  }
  std::vector<std::string> errors;
  for (const auto& s : settings) assign(doc, s, errors);
  if (!errors.empty()) {
    for (auto& e : errors) e = study.path + ": override " + e;
    throw StudyError(study.path, errors);
  }
  std::ostringstream text;
  text << doc << "\n";
  const std::string base = std::filesystem::path(study.path).parent_path().string();
  return parse_study(text.str(), study.path, base.empty() ? "." : base);
}

}  // namespace creepdem::study
