#pragma once
// Reading and validating case files (schema: docs/case-format.md).

#include <stdexcept>
#include <string>
#include <vector>

#include "granflow/case/case_config.hpp"

namespace granflow {

// A case-file error. what() is the full message, formatted as
//   "<file>:<line>: <key path>: <problem> (allowed: <values>)"
// where line is 1-based (0 if unknown) and the key path is dotted, e.g. "grid.cells[1]".
class CaseError : public std::runtime_error {
 public:
  CaseError(std::string file, int line, std::string key, std::string problem);
  const std::string& file() const { return file_; }
  int line() const { return line_; }
  const std::string& key() const { return key_; }
  const std::string& problem() const { return problem_; }

 private:
  std::string file_;
  int line_;
  std::string key_;
  std::string problem_;
};

// Parses and validates a case file. Throws CaseError on any problem (including a missing or
// unreadable file, and YAML syntax errors); never returns a partially valid case.
CaseConfig loadCase(const std::string& path);
// The text of a case file, as loadCase reads it. Throws CaseError for a missing or unreadable file.
std::string readCaseText(const std::string& path);

// The option prefixes of the solvers' PETSc objects, the keys solver_options accepts ("ns" is
// -ns_ksp_type ...).
std::vector<std::string> solverOptionPrefixes();

// Every key the parser accepts, by the "## " section of docs/case-format.md whose key tables list
// them (tests/unit/test_case_format_doc.cpp checks the document against it).
struct SectionKeys {
  std::string section;
  std::vector<std::string> keys;
};
std::vector<SectionKeys> acceptedKeys();

// The same for text already in memory; `source_name` stands in for the file name in errors.
CaseConfig parseCase(const std::string& yaml_text, const std::string& source_name = "<string>");

}  // namespace granflow
