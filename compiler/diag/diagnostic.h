// Diagnostics: what went wrong, where, and how to show it.
//
// Every phase reports into a `Diagnostics` list and keeps going; nothing throws on a user error.
// Which kinds exist, their severity, stable code and message live in diagnostic_kinds.def.
#pragma once

#include <cstddef>
#include <initializer_list>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "compiler/diag/source.h"

namespace huddle::diag {

enum class Severity { Error, Warning, Note };

enum class DiagKind {
#define DIAG(kind, severity, code, format) kind,
#include "compiler/diag/diagnostic_kinds.def"
#undef DIAG
};

struct KindInfo {
  DiagKind kind;
  std::string_view name;  // the enumerator, e.g. "UnknownRole"
  Severity severity;
  std::string_view code;    // e.g. "PB202"
  std::string_view format;  // with {0}, {1}… placeholders
};

// Every kind, in table order.
std::span<const KindInfo> all_kinds();
const KindInfo& info(DiagKind kind);
std::string_view severity_name(Severity severity);  // "error", "warning", "note"

// Replaces {0}, {1}… in `format` by `args`.
std::string format_message(std::string_view format, std::span<const std::string> args);

struct Diagnostic {
  DiagKind kind{};
  Severity severity = Severity::Error;
  std::string code;
  std::string message;
  SourceRange range;              // may be invalid for a diagnostic about a whole file
  std::vector<Diagnostic> notes;  // related places: "first declared here"
  bool promoted = false;          // a warning made an error by -Werror (warning_policy.h)
};

Diagnostic make_diagnostic(DiagKind kind, SourceRange range,
                           std::initializer_list<std::string> args);

// The collecting emitter: phases append to it, the driver renders it afterwards.
class Diagnostics {
 public:
  // Appends a diagnostic and returns it so that notes can be attached.
  Diagnostic& report(DiagKind kind, SourceRange range,
                     std::initializer_list<std::string> args = {});
  // Attaches a note to the diagnostic `report` returned.
  static void add_note(Diagnostic& to, DiagKind kind, SourceRange range,
                       std::initializer_list<std::string> args = {});

  const std::vector<Diagnostic>& all() const { return list_; }
  // For the driver's warning policy (warning_policy.h), which removes and promotes warnings.
  std::vector<Diagnostic>& mutable_all() { return list_; }
  std::size_t error_count() const;
  std::size_t warning_count() const;
  bool has_errors() const { return error_count() > 0; }
  void append(const Diagnostics& other);
  // Orders by file, line, column (stable for equal positions), as a user reads a file.
  void sort_by_position();

 private:
  std::vector<Diagnostic> list_;
};

// `FILE:LINE:COL: error[CODE]: message`, then the source line and a caret under the span,
// then each note the same way (GCC and Clang style, so editors can jump to the position).
std::string render_console(const Diagnostic& diagnostic, const SourceManager& sources);

}  // namespace huddle::diag
