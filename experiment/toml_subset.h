// The syntax of an experiment file: a small subset of TOML (https://toml.io), so that editors
// colour it and people know it, read with the position of every key and value so that the
// experiment file's checks (experiment_file.h) can say where a problem is, in the compiler's
// diagnostic style. The subset (docs/experiments.md repeats it):
//   # a comment, to the end of the line
//   key = value                  bare keys: letters, digits, `_` and `-`
//   [table]  [table.name]        a table header; a part may be "quoted" (`[configuration."a b"]`)
//   values: "strings" (escapes \" \\ \n \t \uXXXX), numbers (123, -0.5, 1e-3), true, false, and
//   [arrays, of, values] (nested, over several lines, a trailing comma allowed).
// Not in the subset: dotted keys, literal and multi-line strings, inline tables, dates. A
// duplicate key or table is an error, as in TOML.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "compiler/diag/diagnostic.h"
#include "compiler/diag/source.h"

namespace huddle::experiment::toml {

struct Value {
  enum class Kind { String, Number, Boolean, Array };
  Kind kind = Kind::String;
  std::string text;  // String: the decoded string; Number: its spelling
  double number = 0;
  bool boolean = false;
  std::vector<Value> items;  // Array
  diag::SourceRange range;
};

struct Entry {
  std::string key;
  diag::SourceRange key_range;
  Value value;
};

struct Table {
  std::vector<std::string> path;  // {} for the root, {"configuration", "DSI"} for a header
  diag::SourceRange range;        // the header (the root: invalid)
  std::vector<Entry> entries;     // in the file's order
};

// Every table of the file, the root first, then the headers in the file's order. Syntax errors
// are added to `problems` (codes EX1xx, docs/experiments.md); reading goes on at the next line.
std::vector<Table> parse(const diag::SourceManager& sources, diag::FileId file,
                         std::vector<diag::Diagnostic>& problems);

// How a value's kind is named in messages: "a string", "a number", "true or false", "an array".
std::string_view kind_name(Value::Kind kind);

// A diagnostic of the experiment file's own (code EXnnn), for the compiler's console emitter.
diag::Diagnostic problem(std::string_view code, const diag::SourceRange& range,
                         std::string message);

}  // namespace huddle::experiment::toml
