#include "granflow/case/case_yaml.hpp"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <climits>
#include <cmath>
#include <cstdio>
#include <map>
#include <sstream>
#include <system_error>

#include <yaml-cpp/eventhandler.h>

#include "granflow/case/case_parser.hpp"

namespace granflow::case_detail {

namespace {

// 1-based line of a mark or node, or `fallback` where yaml-cpp has none (e.g. an empty value).
int lineOf(const YAML::Mark& mark, int fallback) {
  return mark.line >= 0 ? mark.line + 1 : fallback;
}
int lineOf(const YAML::Node& node, int fallback) {
  return lineOf(node.Mark(), fallback);
}

enum class NumberStatus { Ok, NotANumber, OutOfRange };

// YAML 1.2 core-schema decimal: [-+]? (digits [. digits?] | . digits) ([eE] [-+]? digits)?
bool isDecimal(std::string_view s) {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::size_t digits = 0;
  while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  if (i < s.size() && s[i] == '.') {
    ++i;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++digits;
  }
  if (digits == 0) return false;
  if (i < s.size() && (s[i] == 'e' || s[i] == 'E')) {
    ++i;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
    std::size_t exponent_digits = 0;
    while (i < s.size() && std::isdigit(static_cast<unsigned char>(s[i]))) ++i, ++exponent_digits;
    if (exponent_digits == 0) return false;
  }
  return i == s.size();
}

// Infinity and NaN spelt as YAML (".inf", "-.Inf", ".nan") or as C ("inf", "nan", "infinity").
bool isNonFinite(std::string_view s) {
  std::string lower;
  for (char c : s) lower += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (!lower.empty() && (lower[0] == '+' || lower[0] == '-')) lower.erase(0, 1);
  if (!lower.empty() && lower[0] == '.') lower.erase(0, 1);
  return lower == "inf" || lower == "infinity" || lower == "nan";
}

NumberStatus parseNumber(std::string_view text, double& out) {
  if (isNonFinite(text)) return NumberStatus::OutOfRange;
  if (!isDecimal(text)) return NumberStatus::NotANumber;
  if (text.front() == '+') text.remove_prefix(1);  // from_chars takes '-' only
  const auto result = std::from_chars(text.data(), text.data() + text.size(), out);
  if (result.ec == std::errc::result_out_of_range) return NumberStatus::OutOfRange;
  if (result.ec != std::errc() || result.ptr != text.data() + text.size())
    return NumberStatus::NotANumber;
  if (!std::isfinite(out) || std::fabs(out) > kMaxMagnitude) return NumberStatus::OutOfRange;
  return NumberStatus::Ok;
}

// CaseError cuts long quoted text and escapes control characters in it.
std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

// Records where each document starts and ignores the rest.
class DocumentStarts : public YAML::EventHandler {
 public:
  std::vector<YAML::Mark> starts;
  void OnDocumentStart(const YAML::Mark& mark) override { starts.push_back(mark); }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark&, YAML::anchor_t) override {}
  void OnAlias(const YAML::Mark&, YAML::anchor_t) override {}
  void OnScalar(const YAML::Mark&, const std::string&, YAML::anchor_t,
                const std::string&) override {}
  void OnSequenceStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                       YAML::EmitterStyle::value) override {}
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark&, const std::string&, YAML::anchor_t,
                  YAML::EmitterStyle::value) override {}
  void OnMapEnd() override {}
};

}  // namespace

YAML::Node loadSingleDocument(const std::string& text, const std::string& file) {
  // Count documents with a bounded number of steps. A parser stuck on a token it cannot consume
  // reports one "document" after another at the same place; that is a syntax error.
  std::istringstream stream(text);
  YAML::Parser parser(stream);
  DocumentStarts documents;
  while (documents.starts.size() < 3 && parser.HandleNextDocument(documents)) {
    const auto& starts = documents.starts;
    if (starts.size() >= 2 && starts[starts.size() - 1].pos == starts[starts.size() - 2].pos) {
      const auto pos = static_cast<std::size_t>(std::max(starts.back().pos, 0));
      const std::string token = pos < text.size() ? " '" + text.substr(pos, 1) + "'" : "";
      const int line = lineOf(starts.back(), 1);
      throw CaseError(file, line, keyPathAtLine(text, line),
                      "YAML syntax error: unexpected" + token);
    }
  }
  if (documents.starts.size() > 1)
    throw CaseError(file, lineOf(documents.starts[1], 1), kTopLevel,
                    "expected one YAML document, found more ('---' starts another)");
  YAML::Node root = YAML::Load(text);
  if (documents.starts.empty() || root.IsNull())
    throw CaseError(file, 1, kTopLevel, "the case file is empty");
  return root;
}

std::string normaliseLineEndings(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '\r') {
      out += text[i];
    } else if (i + 1 >= text.size() || text[i + 1] != '\n') {
      out += '\n';  // a lone CR (old Mac files) ends a line; in CRLF the LF does
    }
  }
  return out;
}

namespace {

// The indentation and key of a block-map line "  key: ..." (also "  - key: ..."); false for
// other lines (blank, comments, list items without a key, flow-style continuations).
bool keyOfLine(std::string_view line, std::size_t& indent, std::string& key) {
  std::size_t i = 0;
  for (;;) {
    while (i < line.size() && (line[i] == ' ' || line[i] == '\t')) ++i;  // tabs: a YAML error
    if (i + 1 < line.size() && line[i] == '-' && line[i + 1] == ' ') {
      ++i;  // a list item: its key is indented as far as the text after "- "
      continue;
    }
    break;
  }
  // The key is the text before the first ": " (or a final ':'), whatever its characters, so a
  // mangled key is named as written; flow collections and comments are not keys.
  std::size_t end = i;
  while (end < line.size() &&
         !(line[end] == ':' &&
           (end + 1 == line.size() || line[end + 1] == ' ' || line[end + 1] == '\t')))
    ++end;
  if (end == i || end >= line.size()) return false;
  const std::string_view text = line.substr(i, end - i);
  if (text.find_first_of("#[]{},") != std::string_view::npos) return false;
  indent = i;
  key = std::string(text);
  return true;
}

// Openers minus closers of flow collections on a line (quotes and comments are not skipped:
// this only guides an error message).
int flowBalance(std::string_view line) {
  int balance = 0;
  for (const char c : line) balance += (c == '[' || c == '{') ? 1 : (c == ']' || c == '}') ? -1 : 0;
  return balance;
}

std::vector<std::string_view> splitLines(const std::string& text) {
  std::vector<std::string_view> lines;
  std::size_t start = 0;
  while (start <= text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    lines.push_back(std::string_view(text).substr(start, end - start));
    start = end + 1;
  }
  return lines;
}

std::size_t indentOf(std::string_view line) {
  std::size_t i = 0;
  while (i < line.size() && (line[i] == ' ' || line[i] == '\t' || line[i] == '-')) ++i;
  return i;
}

bool isBlankOrComment(std::string_view line) {
  const std::size_t i = line.find_first_not_of(" \t");
  return i == std::string_view::npos || line[i] == '#';
}

}  // namespace

std::optional<int> unclosedFlowLine(const std::string& text, int line) {
  constexpr int kMaxLinesBack = 100;
  const std::vector<std::string_view> lines = splitLines(text);
  const int last = std::min(line, static_cast<int>(lines.size()));
  int balance = 0;
  for (int i = last; i >= 1 && i > last - kMaxLinesBack; --i) {
    balance += flowBalance(lines[static_cast<std::size_t>(i - 1)]);
    if (balance > 0) return i;
  }
  return std::nullopt;
}

std::string keyPathAtLine(const std::string& text, int line) {
  const std::vector<std::string_view> lines = splitLines(text);
  // yaml-cpp may report the line after the last one; start from the last line with text.
  std::size_t index = std::min(static_cast<std::size_t>(std::max(line, 1)), lines.size()) - 1;
  while (index > 0 && isBlankOrComment(lines[index])) --index;
  // The key on that line or the nearest one above at most as deep, then its parents: the
  // nearest lines above with a key less deep.
  std::size_t limit = indentOf(lines[index]) + 1;
  std::vector<std::string> keys;
  for (std::size_t i = index + 1; i-- > 0;) {
    std::size_t indent = 0;
    std::string key;
    if (!keyOfLine(lines[i], indent, key) || indent >= limit) continue;
    keys.push_back(key);
    if (indent == 0) break;
    limit = indent;
  }
  if (keys.empty()) return kTopLevel;
  std::string path;
  for (auto key = keys.rbegin(); key != keys.rend(); ++key)
    path += (path.empty() ? "" : ".") + *key;
  return path;
}

namespace {

// Walks at most this deep and records at most this many keys, so that aliases cannot make the
// walk long (a valid case is far smaller).
constexpr int kMaxKeyDepth = 32;
constexpr std::size_t kMaxKeysRecorded = 100000;

void recordKeyLines(const YAML::Node& node, const std::string& path, int depth,
                    std::map<std::string, int>& lines) {
  if (depth > kMaxKeyDepth || lines.size() > kMaxKeysRecorded) return;
  if (node.IsMap()) {
    for (auto it = node.begin(); it != node.end(); ++it) {
      if (!it->first.IsScalar()) continue;
      const std::string child = path.empty() ? it->first.Scalar() : path + "." + it->first.Scalar();
      lines.emplace(child, lineOf(it->first, 1));
      recordKeyLines(it->second, child, depth + 1, lines);
    }
  } else if (node.IsSequence()) {
    for (std::size_t i = 0; i < node.size(); ++i) {
      const std::string child = path + "[" + std::to_string(i) + "]";
      lines.emplace(child, lineOf(node[i], 1));
      recordKeyLines(node[i], child, depth + 1, lines);
    }
  }
}

}  // namespace

std::map<std::string, int> keyLines(const YAML::Node& root) {
  std::map<std::string, int> lines;
  recordKeyLines(root, "", 0, lines);
  return lines;
}

void Value::fail(const std::string& problem) const {
  throw CaseError(file ? *file : std::string("<string>"), line, path, problem);
}

Value Value::child(const std::string& key, int key_line) const {
  return Value{YAML::Node(), path.empty() ? key : path + "." + key, key_line, file};
}

Value Value::element(std::size_t index) const {
  const YAML::Node item = node[index];
  return Value{item, path + "[" + std::to_string(index) + "]", lineOf(item, line), file};
}

bool Range::contains(double x) const {
  const bool above = lo_open ? x > lo : x >= lo;
  const bool below = hi_open ? x < hi : x <= hi;
  return above && below;
}

std::string Range::describe() const {
  const bool has_lo = lo > -kMaxMagnitude;
  const bool has_hi = hi < kMaxMagnitude;
  if (has_lo && has_hi)
    return std::string("in ") + (lo_open ? "(" : "[") + formatNumber(lo) + ", " + formatNumber(hi) +
           (hi_open ? ")" : "]");
  if (has_lo) return (lo_open ? "> " : ">= ") + formatNumber(lo);
  if (has_hi) return (hi_open ? "< " : "<= ") + formatNumber(hi);
  return "finite";
}

std::string allowedSuffix(Names allowed) {
  // Lists longer than this (the output fields and monitors) would not leave a message of one
  // short line: their first names, and the count of the rest.
  constexpr std::size_t kMaxListShown = 150;
  std::string list;
  std::size_t shown = 0;
  for (const auto name : allowed) {
    if (list.size() + name.size() + 2 > kMaxListShown) break;
    list += (list.empty() ? "" : ", ") + std::string(name);
    ++shown;
  }
  if (shown < allowed.size())
    list += ", ... and " + std::to_string(allowed.size() - shown) + " more (docs/case-format.md)";
  return " (allowed: " + list + ")";
}

std::string formatNumber(double x) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.10g", x);
  return buffer;
}

std::string describeNode(const YAML::Node& node) {
  switch (node.Type()) {
    case YAML::NodeType::Scalar:
      return quoted(node.Scalar());
    case YAML::NodeType::Sequence:
      return "a list";
    case YAML::NodeType::Map:
      return "a map";
    default:
      return "an empty value";
  }
}

Map::Map(const Value& value) : self_(value) {
  if (!value.node.IsDefined() || value.node.IsNull()) return;
  if (!value.node.IsMap()) value.fail("expected a map of keys, got " + describeNode(value.node));
  for (auto it = value.node.begin(); it != value.node.end(); ++it) {
    const YAML::Node key = it->first;
    const int key_line = lineOf(key, value.line);
    if (!key.IsScalar())
      Value{key, value.path, key_line, value.file}.fail("expected a key name, got " +
                                                        describeNode(key));
    Value entry = value.child(key.Scalar(), key_line);
    if (has(key.Scalar())) entry.fail("duplicate key");
    entry.node = it->second;
    entries_.emplace_back(key.Scalar(), std::move(entry));
  }
}

void Map::allowOnly(Names allowed, std::string_view what) const {
  for (const auto& [key, entry] : entries_)
    if (std::find(allowed.begin(), allowed.end(), key) == allowed.end())
      entry.fail("unknown " + std::string(what) + allowedSuffix(allowed));
}

std::optional<Value> Map::find(std::string_view key) const {
  for (const auto& [name, entry] : entries_)
    if (name == key) return entry;
  return std::nullopt;
}

Value Map::require(std::string_view key) const {
  auto entry = find(key);
  if (!entry) self_.child(std::string(key), self_.line).fail("missing required key");
  return *entry;
}

double toNumber(const Value& v, const Range& range) {
  if (!v.node.IsScalar()) v.fail("expected a number, got " + describeNode(v.node));
  double x = 0.0;
  switch (parseNumber(v.node.Scalar(), x)) {
    case NumberStatus::NotANumber:
      v.fail("expected a number, got " + quoted(v.node.Scalar()));
    case NumberStatus::OutOfRange:
      v.fail("out of range: must be finite with magnitude <= " + formatNumber(kMaxMagnitude) +
             ", got " + quoted(v.node.Scalar()));
    case NumberStatus::Ok:
      break;
  }
  if (!range.contains(x))
    v.fail("out of range: must be " + range.describe() + ", got " + quoted(v.node.Scalar()));
  return x;
}

int toInt(const Value& v, int lo, int hi) {
  if (!v.node.IsScalar()) v.fail("expected an integer, got " + describeNode(v.node));
  double x = 0.0;
  const NumberStatus status = parseNumber(v.node.Scalar(), x);
  if (status == NumberStatus::NotANumber || (status == NumberStatus::Ok && x != std::floor(x)))
    v.fail("expected an integer, got " + quoted(v.node.Scalar()));
  if (status == NumberStatus::OutOfRange || x < lo || x > hi) {
    const std::string bounds = hi == INT_MAX
                                   ? ">= " + std::to_string(lo)
                                   : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
    v.fail("out of range: must be " + bounds + ", got " + quoted(v.node.Scalar()));
  }
  return static_cast<int>(x);
}

std::string toString(const Value& v) {
  if (!v.node.IsScalar()) v.fail("expected a string, got " + describeNode(v.node));
  return v.node.Scalar();
}

std::string toChoice(const Value& v, Names allowed) {
  if (!v.node.IsScalar())
    v.fail("expected one of a fixed set of names, got " + describeNode(v.node) +
           allowedSuffix(allowed));
  const std::string& text = v.node.Scalar();
  if (std::find(allowed.begin(), allowed.end(), text) == allowed.end())
    v.fail("unknown value " + quoted(text) + allowedSuffix(allowed));
  return text;
}

std::vector<Value> toList(const Value& v) {
  if (!v.node.IsSequence()) v.fail("expected a list, got " + describeNode(v.node));
  std::vector<Value> items;
  for (std::size_t i = 0; i < v.node.size(); ++i) items.push_back(v.element(i));
  return items;
}

std::vector<double> toNumbers(const Value& v, std::size_t count, const Range& range) {
  if (!v.node.IsSequence() || v.node.size() != count)
    v.fail("expected a list of " + std::to_string(count) + " numbers, got " +
           (v.node.IsSequence() ? "a list of " + std::to_string(v.node.size())
                                : describeNode(v.node)));
  std::vector<double> numbers;
  for (const Value& item : toList(v)) numbers.push_back(toNumber(item, range));
  return numbers;
}

std::vector<int> toInts(const Value& v, std::size_t count, int lo, int hi) {
  if (!v.node.IsSequence() || v.node.size() != count)
    v.fail("expected a list of " + std::to_string(count) + " integers, got " +
           (v.node.IsSequence() ? "a list of " + std::to_string(v.node.size())
                                : describeNode(v.node)));
  std::vector<int> numbers;
  for (const Value& item : toList(v)) numbers.push_back(toInt(item, lo, hi));
  return numbers;
}

}  // namespace granflow::case_detail
