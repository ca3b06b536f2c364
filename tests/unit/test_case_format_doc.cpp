// docs/case-format.md lists every key the parser accepts and no other: in each "## " section,
// the first column of its key tables (header "key") against acceptedKeys() (case_parser.hpp,
// whose solver keys are the solver registry's), and the parameters of each material model
// (the "`model` | parameters" table) against kRheologyModels.

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include "granflow/case/case_parser.hpp"
#include "granflow/physics/rheology.hpp"

namespace granflow {
namespace {

const std::string kDocument = std::string(GRANFLOW_SOURCE_DIR) + "/docs/case-format.md";

// The cells of a table row "| a | b |", trimmed.
std::vector<std::string> cellsOf(const std::string& row) {
  std::vector<std::string> cells;
  std::string cell;
  bool escaped = false;
  for (std::size_t i = 1; i < row.size(); ++i) {
    const char c = row[i];
    if (c == '|' && !escaped) {
      const auto first = cell.find_first_not_of(' ');
      const auto last = cell.find_last_not_of(' ');
      cells.push_back(first == std::string::npos ? "" : cell.substr(first, last - first + 1));
      cell.clear();
    } else {
      cell += c;
    }
    escaped = c == '\\';
  }
  return cells;
}

// The `quoted` words of a cell.
std::vector<std::string> backticked(const std::string& cell) {
  std::vector<std::string> words;
  for (std::size_t open = cell.find('`'); open != std::string::npos;) {
    const std::size_t close = cell.find('`', open + 1);
    if (close == std::string::npos) break;
    words.push_back(cell.substr(open + 1, close - open - 1));
    open = cell.find('`', close + 1);
  }
  return words;
}

struct DocumentTables {
  std::map<std::string, std::set<std::string>> keys;              // by section
  std::map<std::string, std::set<std::string>> model_parameters;  // by material model
};

DocumentTables readDocument(const std::string& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << "cannot read " << path;
  DocumentTables tables;
  enum class Table { None, Keys, Models, Other } table = Table::None;
  std::string section, line;
  bool header = false;
  while (std::getline(in, line)) {
    if (line.rfind("## ", 0) == 0) {
      section = line.substr(3);
      table = Table::None;
      continue;
    }
    if (line.empty() || line[0] != '|') {
      table = Table::None;
      continue;
    }
    const std::vector<std::string> cells = cellsOf(line);
    if (table == Table::None) {
      header = true;
      table = cells.size() >= 1 && cells[0] == "key" ? Table::Keys
              : cells.size() >= 2 && cells[0] == "`model`" && cells[1] == "parameters"
                  ? Table::Models
                  : Table::Other;
      continue;
    }
    if (header) {  // the |---|---| line
      header = false;
      continue;
    }
    if (table == Table::Keys)
      for (const std::string& key : backticked(cells[0])) tables.keys[section].insert(key);
    if (table == Table::Models && cells.size() >= 2 && !backticked(cells[0]).empty())
      for (const std::string& parameter : backticked(cells[1]))
        tables.model_parameters[backticked(cells[0]).front()].insert(parameter);
  }
  return tables;
}

std::string joined(const std::set<std::string>& names) {
  std::string text;
  for (const std::string& name : names) text += (text.empty() ? "" : ", ") + name;
  return text.empty() ? "(none)" : text;
}

// "missing: a, b; not accepted: c" for a section whose document keys differ from the parser's.
std::string difference(const std::set<std::string>& parser, const std::set<std::string>& doc) {
  std::set<std::string> missing, extra;
  for (const std::string& key : parser)
    if (!doc.count(key)) missing.insert(key);
  for (const std::string& key : doc)
    if (!parser.count(key)) extra.insert(key);
  return "not in the document: " + joined(missing) +
         "; in the document but not accepted: " + joined(extra);
}

TEST(CaseFormatDoc, ListsEveryKeyTheParserAcceptsAndNoOther) {
  const DocumentTables doc = readDocument(kDocument);
  std::set<std::string> sections;
  for (const SectionKeys& accepted : acceptedKeys()) {
    sections.insert(accepted.section);
    const std::set<std::string> parser(accepted.keys.begin(), accepted.keys.end());
    const auto found = doc.keys.find(accepted.section);
    const std::set<std::string> listed =
        found == doc.keys.end() ? std::set<std::string>{} : found->second;
    EXPECT_EQ(parser, listed) << "docs/case-format.md, section \"" << accepted.section
                              << "\": " << difference(parser, listed);
  }
  for (const auto& [section, keys] : doc.keys)
    EXPECT_TRUE(sections.count(section))
        << "docs/case-format.md, section \"" << section << "\" has a key table (" << joined(keys)
        << ") of no section the parser reads";
}

TEST(CaseFormatDoc, ListsTheParametersOfEveryMaterialModel) {
  const DocumentTables doc = readDocument(kDocument);
  std::set<std::string> models;
  for (const RheologyModelInfo& info : kRheologyModels) {
    const std::string name(info.name);
    models.insert(name);
    std::set<std::string> parser;
    for (const RheologyParameterInfo& parameter : info.parameters) parser.emplace(parameter.name);
    const auto found = doc.model_parameters.find(name);
    const std::set<std::string> listed =
        found == doc.model_parameters.end() ? std::set<std::string>{} : found->second;
    EXPECT_EQ(parser, listed) << "docs/case-format.md, material model `" << name
                              << "`: " << difference(parser, listed);
  }
  for (const auto& [model, parameters] : doc.model_parameters)
    EXPECT_TRUE(models.count(model))
        << "docs/case-format.md lists parameters of `" << model << "`, which is no material model";
}

}  // namespace
}  // namespace granflow
