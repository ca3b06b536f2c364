#pragma once
// Overrides of single keys of a case: `granflow run CASE --set KEY=VALUE` and the Python Case's
// `case["KEY"] = value`.
//
// An override edits the case's text, not a parsed tree: the value replaces the key's value where
// it stands, or a missing key is added at the end of its section (creating the sections it needs).
// Comments, layout and the lines of every key above the edit are kept, so the edited text is a
// case file a user can read (it becomes the run folder's case.yaml) and an error in an override
// names the line it now sits on. The edited text is not validated here: parse it (parseCase).

#include <string>
#include <vector>

namespace granflow {

struct CaseOverride {
  std::string key;    // dotted key path: "materials.grains.mu_s", "initial.regions[0].height"
  std::string value;  // one-line YAML value: "0.4", "[0.4, 0.2]", "true", "'a name'"
  std::string text() const { return key + "=" + value; }
};

// Splits "KEY=VALUE" at the first '='. Throws std::invalid_argument for a missing '=', an empty
// key or value, or a value over several lines.
CaseOverride parseOverride(const std::string& assignment);

// `text` with `override_` applied. Throws CaseError (file `source`, with the line and key) where
// the text is not YAML, the key path is malformed, runs through a value that is not a section, or
// would add a list element; or where the value is not a single YAML value.
std::string applyOverride(const std::string& text, const CaseOverride& override_,
                          const std::string& source);
std::string applyOverrides(std::string text, const std::vector<CaseOverride>& overrides,
                           const std::string& source);

}  // namespace granflow
