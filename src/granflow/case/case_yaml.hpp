#pragma once
// Checked access to yaml-cpp nodes, used only by the case parser. Every accessor either returns a
// value of the requested type and range or throws CaseError naming the file, line and key path.
// Scalars are converted here rather than with Node::as<>(), so that no yaml-cpp conversion
// exception, NaN, infinity or silent overflow can slip through.

#include <yaml-cpp/yaml.h>

#include <cstddef>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace granflow::case_detail {

using Names = std::span<const std::string_view>;

// Parses `text` as exactly one YAML document. Throws CaseError (no key path) for an empty text,
// more than one document, or input that yaml-cpp cannot step past; YAML::ParserException for
// other syntax errors. Never calls YAML::LoadAll, which loops forever, allocating, on some
// malformed input in yaml-cpp 0.7 (e.g. a stray ',' at the top level: jbeder/yaml-cpp#1040).
YAML::Node loadSingleDocument(const std::string& text, const std::string& file);

// The key path of errors about the whole document, which has no key of its own.
inline const std::string kTopLevel = "(top level)";

// `text` with CRLF and lone CR (old Mac files) line ends turned into LF. yaml-cpp reads a lone CR
// as part of a line, so a CR-only file would be one long comment or scalar line.
std::string normaliseLineEndings(const std::string& text);

// The dotted path of block-map keys that encloses 1-based `line` of `text` (the key on that line
// or the nearest above, and their parents), found from the indentation alone: for errors where
// yaml-cpp cannot parse the file and so gives no node. kTopLevel where no key encloses it.
std::string keyPathAtLine(const std::string& text, int line);
// The line, at or above `line`, of a '[' or '{' not closed by then: yaml-cpp reports an unclosed
// flow collection where it gave up, often the next key, not where the collection starts.
std::optional<int> unclosedFlowLine(const std::string& text, int line);

// The 1-based line of every map key and list element below `root`, by dotted path
// ("grid.cells", "grid.cells[1]", "initial.regions[0].type").
std::map<std::string, int> keyLines(const YAML::Node& root);

// A node together with where it sits in the file.
struct Value {
  YAML::Node node;
  std::string path;                   // dotted key path, e.g. "grid.cells[1]"
  int line = 0;                       // 1-based; 0 if unknown
  const std::string* file = nullptr;  // owned by the parse call

  [[noreturn]] void fail(const std::string& problem) const;
  Value child(const std::string& key, int key_line) const;  // path "a.key"
  Value element(std::size_t index) const;                   // path "a[i]"
};

// Any number read from a case must be finite and no larger than this in magnitude, so sums and
// products of a few of them cannot overflow.
inline constexpr double kMaxMagnitude = 1e15;

// An interval of allowed numbers, open or closed at each end.
struct Range {
  double lo = -kMaxMagnitude;
  double hi = kMaxMagnitude;
  bool lo_open = false;
  bool hi_open = false;
  bool contains(double x) const;
  std::string describe() const;  // "> 0", ">= 0", "in (0, 1]", ...
};
inline constexpr Range kAnyNumber{};
inline constexpr Range kPositive{0.0, kMaxMagnitude, true, false};
inline constexpr Range kNonNegative{0.0, kMaxMagnitude, false, false};

// " (allowed: a, b, c)", the suffix of every error about a value from a fixed set.
std::string allowedSuffix(Names allowed);
// Numbers in messages, short and without trailing zeros ("0.25", "1e+06").
std::string formatNumber(double x);
// How a value that has the wrong type looks: "'abc'", "a list", "a map", "an empty value".
std::string describeNode(const YAML::Node& node);

// A YAML map whose keys have been checked to be unique plain names. An empty (null) value reads as
// an empty map, so a section written as "physics:" with nothing under it is simply all defaults.
class Map {
 public:
  explicit Map(const Value& value);

  // Rejects any key outside `allowed`; `what` names the keys in the message ("key", "prefix").
  void allowOnly(Names allowed, std::string_view what = "key") const;
  std::optional<Value> find(std::string_view key) const;
  Value require(std::string_view key) const;  // missing: error at this map's line
  bool has(std::string_view key) const { return find(key).has_value(); }
  const std::vector<std::pair<std::string, Value>>& entries() const { return entries_; }
  const Value& value() const { return self_; }

 private:
  Value self_;
  std::vector<std::pair<std::string, Value>> entries_;  // in file order
};

double toNumber(const Value& v, const Range& range = kAnyNumber);
int toInt(const Value& v, int lo, int hi);
std::string toString(const Value& v);
std::string toChoice(const Value& v, Names allowed);
std::vector<Value> toList(const Value& v);
// A list of exactly `count` numbers, each in `range`.
std::vector<double> toNumbers(const Value& v, std::size_t count, const Range& range = kAnyNumber);
std::vector<int> toInts(const Value& v, std::size_t count, int lo, int hi);

// Reads a value that names one entry of `table`, an array of records with a `name` member: the
// tables of material models, region types, solvers and so on, where adding an entry is one line.
template <typename Table>
std::vector<std::string_view> namesOf(const Table& table) {
  std::vector<std::string_view> names;
  for (const auto& entry : table) names.push_back(entry.name);
  return names;
}
template <typename Table>
const auto& toEntry(const Value& v, const Table& table) {
  const std::string chosen = toChoice(v, namesOf(table));
  for (const auto& entry : table)
    if (entry.name == chosen) return entry;
  v.fail("unknown value '" + chosen + "'");  // unreachable: toChoice accepted it
}

}  // namespace granflow::case_detail
