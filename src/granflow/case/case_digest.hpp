#pragma once
// Digests of a case file's top-level sections, so that a checkpoint can record the settings it
// was written with and a restart can say which sections changed. The digest is of a canonical
// form of the parsed YAML (maps sorted by key, flow or block style alike, comments ignored), so
// only a change of content counts.

#include <map>
#include <string>
#include <vector>

namespace granflow {

// Section name -> 16 hex digits. Throws CaseError if the text is not YAML.
std::map<std::string, std::string> caseSectionDigests(const std::string& yaml_text,
                                                      const std::string& source_name);

// The sections a restart may change without changing the physics it continues: the run's
// length, what it writes and how the linear solvers are tuned.
bool sectionMayChangeAtRestart(const std::string& section);

// "a=1;b=2" and back: how the digests travel in one checkpoint label.
std::string encodeDigests(const std::map<std::string, std::string>& digests);
std::map<std::string, std::string> decodeDigests(const std::string& text);

// The sections whose digests differ (or that only one side has), in name order.
std::vector<std::string> changedSections(const std::map<std::string, std::string>& before,
                                         const std::map<std::string, std::string>& after);

}  // namespace granflow
