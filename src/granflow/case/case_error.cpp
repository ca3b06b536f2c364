// CaseError's message: "<file>:<line>: <key path>: <problem>", always one line of bounded length,
// whatever the case file holds (keys and values are copied into messages).

#include <algorithm>
#include <cstddef>
#include <cstdio>
#include <string>
#include <utility>

#include "granflow/case/case_parser.hpp"

namespace granflow {

namespace {

constexpr std::size_t kMaxKeyShown = 80;     // characters of a key path shown before "..."
constexpr std::size_t kMaxQuotedShown = 40;  // of a quoted value in the problem
// The whole message is at most this long (so "granflow: error: " and it fit 300 characters)
// unless the file's own name is long; key path and problem then still get kMinMessageBody.
constexpr std::size_t kMaxMessage = 280;
constexpr std::size_t kMinMessageBody = 160;

// The escape of one ASCII control character: "\0", "\n", ... or "\x01".
std::string asciiEscape(unsigned char byte) {
  switch (byte) {
    case '\0':
      return "\\0";
    case '\n':
      return "\\n";
    case '\r':
      return "\\r";
    case '\t':
      return "\\t";
    default: {
      char code[8];
      std::snprintf(code, sizeof code, "\\x%02x", byte);
      return code;
    }
  }
}

// The UTF-8 length of a Unicode line break, C1 control or byte-order mark at `text[i]` (U+0085
// and U+2028/9 end a line in some terminals and editors, U+FEFF is invisible), else 0.
std::size_t unicodeControlAt(const std::string& text, std::size_t i, unsigned& code_point) {
  const auto at = [&](std::size_t k) {
    return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u;
  };
  if (at(i) == 0xC2 && at(i + 1) >= 0x80 && at(i + 1) <= 0x9F) {
    code_point = at(i + 1);
    return 2;
  }
  if (at(i) == 0xE2 && at(i + 1) == 0x80 && (at(i + 2) == 0xA8 || at(i + 2) == 0xA9)) {
    code_point = 0x2000 + (at(i + 2) - 0x80);
    return 3;
  }
  if (at(i) == 0xEF && at(i + 1) == 0xBB && at(i + 2) == 0xBF) {
    code_point = 0xFEFF;
    return 3;
  }
  return 0;
}

// Control characters would split the message or hide in a terminal: C-style escapes instead.
std::string escapeControls(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (std::size_t i = 0; i < text.size(); ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    unsigned code_point = 0;
    if (const std::size_t length = unicodeControlAt(text, i, code_point)) {
      char code[12];
      std::snprintf(code, sizeof code, "\\u%04x", code_point);
      out += code;
      i += length - 1;
    } else if (byte < 0x20 || byte == 0x7f) {
      out += asciiEscape(byte);
    } else {
      out += text[i];
    }
  }
  return out;
}

// The first `limit` bytes of `text`, moved back so as not to split a UTF-8 character.
std::string prefixOf(const std::string& text, std::size_t limit) {
  std::size_t end = std::min(limit, text.size());
  while (end > 0 && end < text.size() && (static_cast<unsigned char>(text[end]) & 0xC0) == 0x80)
    --end;
  return text.substr(0, end);
}

// `text` cut to `limit` characters, with "..." and its length.
std::string shortened(const std::string& text, std::size_t limit) {
  if (text.size() <= limit) return text;
  return prefixOf(text, limit) + "... (" + std::to_string(text.size()) + " characters)";
}

// Cuts every single-quoted run of the problem ('value') to kMaxQuotedShown characters, so a
// huge value copied into a message leaves the rest of it (such as an allowed list) readable.
std::string shortenQuoted(const std::string& problem) {
  std::string out;
  std::size_t pos = 0;
  while (pos < problem.size()) {
    const std::size_t open = problem.find('\'', pos);
    const std::size_t close = open == std::string::npos ? open : problem.find('\'', open + 1);
    if (close == std::string::npos) {
      out += problem.substr(pos);
      break;
    }
    out += problem.substr(pos, open + 1 - pos);
    out += shortened(problem.substr(open + 1, close - open - 1), kMaxQuotedShown);
    out += '\'';
    pos = close + 1;
  }
  return out;
}

// A key with spaces at either end or a ": " inside (a quoted YAML key) is shown in double quotes,
// so that "FILE:LINE: KEY: problem" still reads one way.
std::string shownKey(const std::string& key) {
  const std::string shown = shortened(escapeControls(key), kMaxKeyShown);
  const bool plain =
      shown.empty() || (shown.front() != ' ' && shown.back() != ' ' &&
                        shown.find(": ") == std::string::npos && shown.front() != '"');
  if (plain) return shown;
  std::string out = "\"";
  for (const char c : shown) out += c == '"' ? std::string("\\\"") : std::string(1, c);
  return out + "\"";
}

std::string formatCaseError(const std::string& file, int line, const std::string& key,
                            const std::string& problem) {
  const std::string shown_key = shownKey(key);
  std::string body = shown_key.empty() ? "" : shown_key + ": ";
  body += shortenQuoted(escapeControls(problem));
  // The last resort, for many long parts at once; an allowed list that fits is kept whole.
  const std::string where = escapeControls(file) + ":" + std::to_string(line) + ": ";
  const std::size_t max_body =
      std::max(kMinMessageBody, kMaxMessage - std::min(kMaxMessage, where.size()));
  if (body.size() > max_body) body = prefixOf(body, max_body - 3) + "...";
  return where + body;
}

}  // namespace

CaseError::CaseError(std::string file, int line, std::string key, std::string problem)
    : std::runtime_error(formatCaseError(file, line, key, problem)),
      file_(std::move(file)),
      line_(line),
      key_(std::move(key)),
      problem_(std::move(problem)) {}

}  // namespace granflow
