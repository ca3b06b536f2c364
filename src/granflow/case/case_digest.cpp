#include "granflow/case/case_digest.hpp"

#include <yaml-cpp/yaml.h>

#include <cstdint>
#include <set>
#include <sstream>

#include "granflow/case/case_parser.hpp"
#include "granflow/case/case_yaml.hpp"
#include "granflow/util/text.hpp"

namespace granflow {
namespace {

void canonical(const YAML::Node& node, std::string& out) {
  if (node.IsMap()) {
    std::map<std::string, YAML::Node> sorted;
    for (const auto& entry : node) sorted[entry.first.Scalar()] = entry.second;
    out += '{';
    for (const auto& [key, value] : sorted) {
      out += key + ':';
      canonical(value, out);
      out += ',';
    }
    out += '}';
  } else if (node.IsSequence()) {
    out += '[';
    for (const auto& element : node) {
      canonical(element, out);
      out += ',';
    }
    out += ']';
  } else if (node.IsScalar()) {
    out += '"' + node.Scalar() + '"';
  }
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t hash = 14695981039346656037ULL;
  for (unsigned char c : text) hash = (hash ^ c) * 1099511628211ULL;
  return hash;
}

}  // namespace

std::map<std::string, std::string> caseSectionDigests(const std::string& yaml_text,
                                                      const std::string& source_name) {
  const YAML::Node root = case_detail::loadSingleDocument(yaml_text, source_name);
  std::map<std::string, std::string> digests;
  if (!root.IsMap()) return digests;
  for (const auto& entry : root) {
    std::string text;
    canonical(entry.second, text);
    digests[entry.first.Scalar()] = hexDigits(fnv1a(text));
  }
  return digests;
}

bool sectionMayChangeAtRestart(const std::string& section) {
  static const std::set<std::string> free{"name", "description", "time", "output",
                                          "solver_options"};
  return free.count(section) != 0;
}

std::string encodeDigests(const std::map<std::string, std::string>& digests) {
  std::string text;
  for (const auto& [section, digest] : digests)
    text += (text.empty() ? "" : ";") + section + "=" + digest;
  return text;
}

std::map<std::string, std::string> decodeDigests(const std::string& text) {
  std::map<std::string, std::string> digests;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ';')) {
    const auto equals = item.find('=');
    if (equals != std::string::npos) digests[item.substr(0, equals)] = item.substr(equals + 1);
  }
  return digests;
}

std::vector<std::string> changedSections(const std::map<std::string, std::string>& before,
                                         const std::map<std::string, std::string>& after) {
  std::set<std::string> names;
  for (const auto& entry : before) names.insert(entry.first);
  for (const auto& entry : after) names.insert(entry.first);
  std::vector<std::string> changed;
  for (const auto& name : names) {
    const auto b = before.find(name), a = after.find(name);
    if (b == before.end() || a == after.end() || b->second != a->second) changed.push_back(name);
  }
  return changed;
}

}  // namespace granflow
