#include "granflow/case/case_overrides.hpp"

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <optional>
#include <stdexcept>

#include "granflow/case/case_parser.hpp"
#include "granflow/case/case_yaml.hpp"

namespace granflow {
namespace {

using case_detail::loadSingleDocument;
using case_detail::normaliseLineEndings;

// One step of a key path: a map key ("grains") or a list index ("[0]").
struct PathStep {
  std::string key;
  std::optional<std::size_t> index;
};

std::vector<PathStep> splitKeyPath(const std::string& path, const std::string& source) {
  const auto bad = [&](const std::string& why) {
    throw CaseError(source, 0, path, "not a key path (" + why + "): write it as section.key[.key]");
  };
  std::vector<PathStep> steps;
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1 || steps.empty()) bad("a bad [index]");
      std::size_t index = 0;
      for (std::size_t c = i + 1; c < close; ++c) {
        if (!std::isdigit(static_cast<unsigned char>(path[c])) || index > 100000)
          bad("a bad [index]");
        index = index * 10 + static_cast<std::size_t>(path[c] - '0');
      }
      steps.push_back({"", index});
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
      continue;
    }
    std::size_t end = i;
    while (end < path.size() && path[end] != '.' && path[end] != '[') {
      const char c = path[end];
      if (!std::isalnum(static_cast<unsigned char>(c)) && c != '_' && c != '-')
        bad(std::string("the character '") + c + "'");
      ++end;
    }
    if (end == i) bad("an empty key");
    steps.push_back({path.substr(i, end - i), std::nullopt});
    i = end;
    if (i < path.size() && path[i] == '.') {
      ++i;
      if (i == path.size()) bad("an empty key");
    }
  }
  if (steps.empty()) bad("an empty key");
  return steps;
}

// Where a node sits: the node, and for a map entry its key's mark (the key is a plain name).
struct Located {
  YAML::Node node;
  std::optional<YAML::Mark> key_mark;
  std::string key;
};

std::optional<Located> child(const YAML::Node& parent, const PathStep& step) {
  if (step.index) {
    if (!parent.IsSequence() || *step.index >= parent.size()) return std::nullopt;
    return Located{parent[*step.index], std::nullopt, ""};
  }
  if (!parent.IsMap()) return std::nullopt;
  for (auto it = parent.begin(); it != parent.end(); ++it)
    if (it->first.IsScalar() && it->first.Scalar() == step.key)
      return Located{it->second, it->first.Mark(), step.key};
  return std::nullopt;
}

std::string joinPath(const std::vector<PathStep>& steps, std::size_t count) {
  std::string path;
  for (std::size_t i = 0; i < count; ++i) {
    if (steps[i].index) {
      path += '[';
      path += std::to_string(*steps[i].index);
      path += ']';
    } else {
      if (!path.empty()) path += '.';
      path += steps[i].key;
    }
  }
  return path;
}

// The text's lines as [begin, end) offsets (end at the '\n' or the text's end).
struct Lines {
  explicit Lines(const std::string& text) : text_(text) {
    std::size_t begin = 0;
    while (begin <= text.size()) {
      const std::size_t end = std::min(text.find('\n', begin), text.size());
      spans.push_back({begin, end});
      if (end == text.size()) break;
      begin = end + 1;
    }
  }
  std::size_t indent(std::size_t line) const {
    std::size_t i = spans[line].first;
    while (i < spans[line].second && text_[i] == ' ') ++i;
    return i - spans[line].first;
  }
  bool blankOrComment(std::size_t line) const {
    const std::size_t i = spans[line].first + indent(line);
    return i >= spans[line].second || text_[i] == '#';
  }
  bool startsWithDash(std::size_t line) const {
    const std::size_t i = spans[line].first + indent(line);
    return i < spans[line].second && text_[i] == '-' &&
           (i + 1 == spans[line].second || text_[i + 1] == ' ');
  }
  // The last line of the block that `first` opens: the following lines indented deeper than
  // `column` (or, with `dash_at_column`, list items at it), blank and comment lines inside.
  std::size_t blockEnd(std::size_t first, std::size_t column, bool dash_at_column) const {
    std::size_t last = first;
    for (std::size_t line = first + 1; line < spans.size(); ++line) {
      if (blankOrComment(line)) continue;
      const std::size_t in = indent(line);
      if (in > column || (dash_at_column && in == column && startsWithDash(line)))
        last = line;
      else
        break;
    }
    return last;
  }
  std::vector<std::pair<std::size_t, std::size_t>> spans;

 private:
  const std::string& text_;
};

// The end of a flow value (scalar, quoted scalar, [list], {map}) that starts at `pos`; `in_flow`:
// it is an entry of a [list] or {map}, where ',', ']' and '}' end a plain scalar.
std::size_t endOfFlowValue(const std::string& text, std::size_t pos, bool in_flow = false) {
  const auto skipQuoted = [&](std::size_t p) {  // p at the opening quote; returns past the close
    const char quote = text[p++];
    while (p < text.size()) {
      if (quote == '"' && text[p] == '\\') {
        p += 2;
        continue;
      }
      if (text[p] == quote) {
        if (quote == '\'' && p + 1 < text.size() && text[p + 1] == '\'') {
          p += 2;
          continue;
        }
        return p + 1;
      }
      ++p;
    }
    return p;
  };
  const char first = text[pos];
  if (first == '"' || first == '\'') return skipQuoted(pos);
  if (first == '[' || first == '{') {
    int depth = 0;
    std::size_t p = pos;
    while (p < text.size()) {
      const char c = text[p];
      if (c == '"' || c == '\'') {
        p = skipQuoted(p);
        continue;
      }
      if (c == '#' && p > 0 && std::isspace(static_cast<unsigned char>(text[p - 1]))) {
        p = std::min(text.find('\n', p), text.size());  // a comment inside a flow over lines
        continue;
      }
      if (c == '[' || c == '{') ++depth;
      if ((c == ']' || c == '}') && --depth == 0) return p + 1;
      ++p;
    }
    return p;
  }
  // A plain scalar: up to a comment or the line's end, without trailing blanks.
  std::size_t end = pos;
  const auto ends = [&](char c) {
    return c == '\n' || (in_flow && (c == ',' || c == ']' || c == '}')) ||
           (c == '#' && std::isspace(static_cast<unsigned char>(text[end - 1])));
  };
  while (end < text.size() && !ends(text[end])) ++end;
  while (end > pos && std::isspace(static_cast<unsigned char>(text[end - 1]))) --end;
  return end;
}

// The offset just past the ':' that follows a plain key starting at `key_mark`.
std::size_t afterColon(const std::string& text, const YAML::Mark& key_mark,
                       const std::string& key) {
  std::size_t p = static_cast<std::size_t>(key_mark.pos);
  if (text[p] == '"' || text[p] == '\'')
    p = endOfFlowValue(text, p);
  else
    p += key.size();
  while (p < text.size() && (text[p] == ' ' || text[p] == '\t')) ++p;
  if (p >= text.size() || text[p] != ':')
    throw std::logic_error("case override: no ':' after the key '" + key + "'");
  return p + 1;
}

bool isFlow(const YAML::Node& node) {
  return (node.IsSequence() || node.IsMap()) && node.Style() == YAML::EmitterStyle::Flow;
}

// Whether `node` was written as an empty value ("key:" with nothing after it on the line).
bool writtenEmpty(const std::string& text, const Located& at) {
  if (!at.node.IsNull() || !at.key_mark) return false;
  const std::size_t p = afterColon(text, *at.key_mark, at.key);
  const std::size_t value = text.find_first_not_of(" \t", p);
  return value == std::string::npos || text[value] == '\n' || text[value] == '#';
}

// The nested block text "key: value" for keys that the text lacks, at `column`.
std::string blockEntries(const std::vector<PathStep>& keys, std::size_t from, std::size_t column,
                         const std::string& value) {
  std::string out;
  for (std::size_t i = from; i < keys.size(); ++i) {
    out += std::string(column + 2 * (i - from), ' ') + keys[i].key + ":";
    out += i + 1 == keys.size() ? " " + value + "\n" : "\n";
  }
  return out;
}

std::string flowEntries(const std::vector<PathStep>& keys, std::size_t from,
                        const std::string& value) {
  std::string out = value;
  for (std::size_t i = keys.size(); i-- > from;)
    out = keys[i].key + ": " + (i + 1 == keys.size() ? out : "{" + out + "}");
  return out;
}

bool sameValue(const YAML::Node& a, const YAML::Node& b) {
  if (a.Type() != b.Type()) return false;
  if (a.IsScalar()) return a.Scalar() == b.Scalar();
  if (a.IsSequence()) {
    if (a.size() != b.size()) return false;
    for (std::size_t i = 0; i < a.size(); ++i)
      if (!sameValue(a[i], b[i])) return false;
    return true;
  }
  if (a.IsMap()) {
    if (a.size() != b.size()) return false;
    for (auto it = a.begin(); it != a.end(); ++it) {
      const auto other = child(b, {it->first.Scalar(), std::nullopt});
      if (!other || !sameValue(it->second, other->node)) return false;
    }
  }
  return true;
}

}  // namespace

CaseOverride parseOverride(const std::string& assignment) {
  const std::size_t equals = assignment.find('=');
  if (equals == std::string::npos)
    throw std::invalid_argument("--set " + assignment + ": write KEY=VALUE, e.g. time.end=2");
  CaseOverride result{assignment.substr(0, equals), assignment.substr(equals + 1)};
  const auto trim = [](std::string& s) {
    s.erase(0, s.find_first_not_of(" \t"));
    s.erase(s.find_last_not_of(" \t") + 1);
  };
  trim(result.key);
  trim(result.value);
  if (result.key.empty())
    throw std::invalid_argument("--set " + assignment + ": no key before '='");
  if (result.value.empty())
    throw std::invalid_argument("--set " + assignment + ": no value after '='");
  if (result.value.find_first_of("\r\n") != std::string::npos)
    throw std::invalid_argument("--set " + result.key + ": the value must be on one line");
  return result;
}

std::string applyOverride(const std::string& original, const CaseOverride& override_,
                          const std::string& source) {
  const std::string& key = override_.key;
  const std::string& value = override_.value;
  const std::vector<PathStep> steps = splitKeyPath(key, source);
  if (value.empty() || value.find_first_of("\r\n") != std::string::npos)
    throw CaseError(source, 0, key, "the value must be one YAML value on one line");
  YAML::Node wanted;
  try {
    const YAML::Node holder = YAML::Load("value: " + value);
    wanted = holder["value"];
    if (!holder.IsMap() || holder.size() != 1) throw YAML::Exception(YAML::Mark(), "more than one");
  } catch (const YAML::Exception&) {
    throw CaseError(source, 0, key, "'" + value + "' is not one YAML value");
  }

  const std::string text = normaliseLineEndings(original);
  const YAML::Node root = text.find_first_not_of(" \t\n") == std::string::npos
                              ? YAML::Node(YAML::NodeType::Map)
                              : loadSingleDocument(text, source);
  if (!root.IsMap()) throw CaseError(source, 1, key, "the case is not a map of sections");

  // Walk down as far as the text goes.
  Located at{root, std::nullopt, ""};
  std::size_t found = 0;
  bool in_flow = false;  // inside a [list] or {map}
  for (; found < steps.size(); ++found) {
    const auto next = child(at.node, steps[found]);
    if (!next) break;
    in_flow = in_flow || isFlow(at.node);
    at = *next;
  }
  const auto lineOfMark = [](const YAML::Mark& mark) {
    return static_cast<std::size_t>(mark.line);
  };
  const auto fail = [&](const std::string& problem) {
    const int line = at.key_mark ? at.key_mark->line + 1 : at.node.Mark().line + 1;
    throw CaseError(source, line > 0 ? line : 0, key, problem);
  };
  std::string edited;
  if (found == steps.size()) {
    // The key is there: replace its value, text[begin, end), where it stands.
    const Lines lines(text);
    std::size_t begin = 0, end = 0;
    std::string replacement = value;
    if (at.node.IsScalar() || isFlow(at.node) || (at.node.IsNull() && !writtenEmpty(text, at))) {
      begin = static_cast<std::size_t>(at.node.Mark().pos);
      if (text[begin] == '|' || text[begin] == '>') fail("a block scalar cannot be overridden");
      end = endOfFlowValue(text, begin, in_flow);
    } else if (at.key_mark) {  // empty, or a block list or map under the key
      begin = afterColon(text, *at.key_mark, at.key);
      const std::size_t key_line = lineOfMark(*at.key_mark);
      const std::size_t last =
          lines.blockEnd(key_line, static_cast<std::size_t>(at.key_mark->column), true);
      end = last == key_line ? begin : lines.spans[last].second;
      replacement = " " + value;
    } else {  // a list element written as a block ("- type: box" and the lines under it)
      begin = static_cast<std::size_t>(at.node.Mark().pos);
      const std::size_t first = lineOfMark(at.node.Mark());
      const auto column = static_cast<std::size_t>(at.node.Mark().column);
      end = lines.spans[lines.blockEnd(first, column - 1, false)].second;
    }
    edited = text.substr(0, begin) + replacement + text.substr(end);
  } else {
    // Missing: add it to the deepest section that is there, creating the sections below it.
    for (std::size_t i = found; i < steps.size(); ++i)
      if (steps[i].index)
        throw CaseError(source, 0, key,
                        "there is no " + joinPath(steps, i + 1) +
                            " to set: an override changes list elements that exist, it does not "
                            "add them (set the whole list instead)");
    const std::string parent_path = found == 0 ? "the top level" : joinPath(steps, found);
    if (at.node.IsScalar() || at.node.IsSequence())
      fail("cannot add '" + steps[found].key + "': " + parent_path + " is a " +
           (at.node.IsScalar() ? "value" : "list") + ", not a section");
    if (at.node.IsMap() && isFlow(at.node)) {
      const std::size_t brace = static_cast<std::size_t>(at.node.Mark().pos) + 1;
      edited = text.substr(0, brace) + flowEntries(steps, found, value) +
               (at.node.size() > 0 ? ", " : "") + text.substr(brace);
    } else if (found == 0) {  // the top level: append at the end
      edited = text;
      if (!edited.empty() && edited.back() != '\n') edited += '\n';
      edited += blockEntries(steps, found, 0, value);
    } else {
      // The parent's block: a map under a key (its entries start at their first key's column),
      // an empty section ("physics:", entries two deeper), or a list element's map.
      std::size_t first_line = 0, column = 0, block_column = 0;
      if (at.key_mark) {
        first_line = lineOfMark(*at.key_mark);
        block_column = static_cast<std::size_t>(at.key_mark->column);
      } else {
        first_line = lineOfMark(at.node.Mark());
        block_column = static_cast<std::size_t>(at.node.Mark().column) - 1;
      }
      if (at.node.IsMap() && at.node.size() > 0) {
        column = static_cast<std::size_t>(at.node.begin()->first.Mark().column);
      } else {
        column = block_column + 2;
        if (at.key_mark && !writtenEmpty(text, at)) {  // "physics: ~": drop the null first
          const std::size_t null_at = static_cast<std::size_t>(at.node.Mark().pos);
          const std::size_t null_end = endOfFlowValue(text, null_at);
          edited = text.substr(0, null_at) + text.substr(null_end);
        }
      }
      const std::string& base = edited.empty() ? text : edited;
      const Lines base_lines(base);
      const std::size_t last = base_lines.blockEnd(first_line, block_column, false);
      const std::size_t line_end = base_lines.spans[last].second;  // its '\n', or the text's end
      const std::string entries = blockEntries(steps, found, column, value);
      edited = line_end < base.size()
                   ? base.substr(0, line_end + 1) + entries + base.substr(line_end + 1)
                   : base + "\n" + entries;
    }
  }

  // The edit must read back as the value at the key, and leave the rest a single document.
  Located check{YAML::Node(), std::nullopt, ""};
  try {
    check.node = loadSingleDocument(edited, source);
  } catch (const std::exception& e) {
    throw std::logic_error("case override of " + key + " broke the YAML: " + e.what());
  }
  for (const PathStep& step : steps) {
    const auto next = child(check.node, step);
    if (!next) throw std::logic_error("case override of " + key + " lost the key");
    check = *next;
  }
  if (!sameValue(check.node, wanted))
    throw std::logic_error("case override of " + key + " did not read back as " + value);
  return edited;
}

std::string applyOverrides(std::string text, const std::vector<CaseOverride>& overrides,
                           const std::string& source) {
  for (const CaseOverride& override_ : overrides) text = applyOverride(text, override_, source);
  return text;
}

}  // namespace granflow
