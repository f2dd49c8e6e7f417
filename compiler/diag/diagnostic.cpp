#include "compiler/diag/diagnostic.h"

#include <algorithm>
#include <array>

namespace huddle::diag {
namespace {

constexpr std::array kKinds = {
#define DIAG(kind, severity, code, format) \
  KindInfo{DiagKind::kind, #kind, Severity::severity, code, format},
#include "compiler/diag/diagnostic_kinds.def"
#undef DIAG
};

// The display width of `text` up to code point `column` (1-based), so that the caret lines up
// under a UTF-8 line: one column per code point, tabs kept as tabs.
std::string caret_padding(std::string_view text, std::uint32_t column) {
  std::string padding;
  std::uint32_t current = 1;
  for (std::size_t i = 0; i < text.size() && current < column; ++i) {
    const auto byte = static_cast<unsigned char>(text[i]);
    if ((byte & 0xC0) == 0x80) continue;  // continuation byte: same code point
    padding += byte == '\t' ? '\t' : ' ';
    ++current;
  }
  return padding;
}

// Code points on a line, for the length of a caret run that ends past the line.
std::uint32_t code_points(std::string_view text) {
  std::uint32_t count = 0;
  for (char c : text) count += (static_cast<unsigned char>(c) & 0xC0) != 0x80;
  return count;
}

void render_one(std::string& out, const Diagnostic& d, const SourceManager& sources) {
  if (d.range.valid()) {
    out += sources.file(d.range.file).path;
    out += ':' + std::to_string(d.range.line) + ':' + std::to_string(d.range.column) + ": ";
  }
  out += severity_name(d.severity);
  out += '[' + d.code + "]: " + d.message + (d.promoted ? " [-Werror]\n" : "\n");
  if (!d.range.valid()) return;
  const std::string_view line = sources.line_text(d.range.file, d.range.line);
  // A 1 MB line is not worth quoting in full: the position says where it is.
  if (line.size() > 400) return;
  out += "  ";
  out += line;
  out += "\n  ";
  out += caret_padding(line, d.range.column);
  const std::uint32_t last =
      d.range.end_line == d.range.line ? d.range.end_column : code_points(line) + 1;
  const std::uint32_t width = last > d.range.column ? last - d.range.column : 1;
  out += '^';
  out.append(width - 1, '~');
  out += '\n';
}

}  // namespace

std::span<const KindInfo> all_kinds() { return kKinds; }

const KindInfo& info(DiagKind kind) { return kKinds[static_cast<std::size_t>(kind)]; }

std::string_view severity_name(Severity severity) {
  switch (severity) {
    case Severity::Error:
      return "error";
    case Severity::Warning:
      return "warning";
    case Severity::Note:
      return "note";
  }
  return "error";
}

std::string format_message(std::string_view format, std::span<const std::string> args) {
  std::string out;
  out.reserve(format.size() + 16);
  for (std::size_t i = 0; i < format.size(); ++i) {
    if (format[i] == '{' && i + 2 < format.size() && format[i + 2] == '}' && format[i + 1] >= '0' &&
        format[i + 1] <= '9') {
      const auto index = static_cast<std::size_t>(format[i + 1] - '0');
      if (index < args.size()) out += args[index];
      i += 2;
      continue;
    }
    out += format[i];
  }
  return out;
}

Diagnostic make_diagnostic(DiagKind kind, SourceRange range,
                           std::initializer_list<std::string> args) {
  const KindInfo& k = info(kind);
  Diagnostic d;
  d.kind = kind;
  d.severity = k.severity;
  d.code = std::string(k.code);
  d.message = format_message(k.format, std::span<const std::string>(args.begin(), args.size()));
  d.range = range;
  return d;
}

Diagnostic& Diagnostics::report(DiagKind kind, SourceRange range,
                                std::initializer_list<std::string> args) {
  list_.push_back(make_diagnostic(kind, range, args));
  return list_.back();
}

void Diagnostics::add_note(Diagnostic& to, DiagKind kind, SourceRange range,
                           std::initializer_list<std::string> args) {
  to.notes.push_back(make_diagnostic(kind, range, args));
}

std::size_t Diagnostics::error_count() const {
  return static_cast<std::size_t>(
      std::count_if(list_.begin(), list_.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::Error; }));
}

std::size_t Diagnostics::warning_count() const {
  return static_cast<std::size_t>(
      std::count_if(list_.begin(), list_.end(),
                    [](const Diagnostic& d) { return d.severity == Severity::Warning; }));
}

void Diagnostics::append(const Diagnostics& other) {
  list_.insert(list_.end(), other.list_.begin(), other.list_.end());
}

void Diagnostics::sort_by_position() {
  std::stable_sort(list_.begin(), list_.end(), [](const Diagnostic& a, const Diagnostic& b) {
    // File-level diagnostics (no position) come first within their file.
    if (a.range.file != b.range.file) return a.range.file < b.range.file;
    if (a.range.line != b.range.line) return a.range.line < b.range.line;
    return a.range.column < b.range.column;
  });
}

std::string render_console(const Diagnostic& diagnostic, const SourceManager& sources) {
  std::string out;
  render_one(out, diagnostic, sources);
  for (const Diagnostic& note : diagnostic.notes) render_one(out, note, sources);
  return out;
}

}  // namespace huddle::diag
