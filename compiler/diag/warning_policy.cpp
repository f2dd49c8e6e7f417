#include "compiler/diag/warning_policy.h"

#include <algorithm>
#include <cstdint>
#include <tuple>

namespace huddle::diag {
namespace {

constexpr std::string_view kDisable = "-Wno-";
constexpr std::string_view kAsErrors = "-Werror";
constexpr std::string_view kDirective = "huddle:";
constexpr std::string_view kAllow = "allow";

const KindInfo* kind_of_code(std::string_view code) {
  for (const KindInfo& k : all_kinds()) {
    if (k.code == code) return &k;
  }
  return nullptr;
}

// Why `code` cannot be silenced, or nullopt when it is a warning's.
std::optional<std::string> not_a_warning(std::string_view code) {
  const KindInfo* kind = kind_of_code(code);
  if (kind == nullptr) return "`" + std::string(code) + "` is no warning's code";
  if (kind->severity != Severity::Warning) {
    return "`" + std::string(code) + "` is an " + std::string(severity_name(kind->severity)) +
           ", and only warnings can be silenced";
  }
  return std::nullopt;
}

bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r'; }

// Where the comment on `line` starts (`#` or `//`: the language has no strings, so the first
// one starts it), or npos.
std::size_t comment_start(std::string_view line) {
  for (std::size_t i = 0; i < line.size(); ++i) {
    if (line[i] == '#') return i;
    if (line[i] == '/' && i + 1 < line.size() && line[i + 1] == '/') return i;
  }
  return std::string_view::npos;
}

bool comment_only(std::string_view line) {
  const std::size_t start = comment_start(line);
  return start != std::string_view::npos &&
         std::all_of(line.begin(), line.begin() + static_cast<std::ptrdiff_t>(start), is_space);
}

std::uint32_t column_of(std::string_view line, std::size_t byte) {
  std::uint32_t column = 1;
  for (std::size_t i = 0; i < byte && i < line.size(); ++i) {
    column += (static_cast<unsigned char>(line[i]) & 0xC0) != 0x80;
  }
  return column;
}

// One `huddle: allow CODE…` comment: its codes, each with its range.
struct AllowComment {
  std::vector<std::pair<std::string, SourceRange>> codes;
};

// Reads the comment of `line` (number `number` of `file`) when it is a `huddle:` directive;
// a malformed one is reported.
std::optional<AllowComment> read_directive(std::string_view line, FileId file, std::uint32_t number,
                                           Diagnostics& diagnostics) {
  const std::size_t start = comment_start(line);
  if (start == std::string_view::npos) return std::nullopt;
  std::size_t i = start + (line[start] == '#' ? 1 : 2);
  auto skip_space = [&] {
    while (i < line.size() && is_space(line[i])) ++i;
  };
  auto range = [&](std::size_t from, std::size_t to) {
    return SourceRange{file, number, column_of(line, from), number, column_of(line, to)};
  };
  skip_space();
  if (line.substr(i, kDirective.size()) != kDirective) return std::nullopt;
  const std::size_t directive = i;
  i += kDirective.size();
  skip_space();
  if (line.substr(i, kAllow.size()) != kAllow) {
    diagnostics.report(DiagKind::BadAllowComment, range(directive, line.size()),
                       {"expected `huddle: allow CODE…`, e.g. `# huddle: allow PB503`"});
    return std::nullopt;
  }
  i += kAllow.size();
  AllowComment allow;
  bool any = false;
  while (true) {
    while (i < line.size() && (is_space(line[i]) || line[i] == ',')) ++i;
    if (i >= line.size()) break;
    const std::size_t from = i;
    while (i < line.size() && !is_space(line[i]) && line[i] != ',') ++i;
    any = true;
    const std::string code(line.substr(from, i - from));
    if (auto why = not_a_warning(code)) {
      diagnostics.report(DiagKind::BadAllowComment, range(from, i), {*why});
    } else {
      allow.codes.emplace_back(code, range(from, i));
    }
  }
  if (!any) {
    diagnostics.report(DiagKind::BadAllowComment, range(directive, line.size()),
                       {"`allow` needs the codes it silences, e.g. `# huddle: allow PB503`"});
  }
  return allow;
}

}  // namespace

bool is_warning_flag(std::string_view argument) {
  return argument == kAsErrors || argument.starts_with(kDisable);
}

std::optional<std::string> add_warning_flag(std::string_view argument, WarningPolicy& policy) {
  if (argument == kAsErrors) {
    policy.as_errors = true;
    return std::nullopt;
  }
  const std::string_view code = argument.substr(kDisable.size());
  if (code.empty()) return std::string("`-Wno-` needs a warning's code, e.g. `-Wno-PB503`");
  if (auto why = not_a_warning(code)) return why;
  if (std::find(policy.disabled.begin(), policy.disabled.end(), code) == policy.disabled.end()) {
    policy.disabled.emplace_back(code);
  }
  return std::nullopt;
}

std::vector<SilencedWarning> apply_warning_policy(const WarningPolicy& policy,
                                                  const SourceManager& sources, FileId file,
                                                  Diagnostics& diagnostics) {
  // The allow comments of `file`, by the line each applies to: the line after the comment, and
  // after a run of comment-only lines that follows it.
  const SourceFile& source = sources.file(file);
  const auto lines = static_cast<std::uint32_t>(source.line_starts.size());
  std::vector<std::vector<std::string>> allowed(lines + 2);
  for (std::uint32_t number = 1; number <= lines; ++number) {
    const std::string_view line = sources.line_text(file, number);
    if (line.find(kDirective) == std::string_view::npos) continue;
    std::optional<AllowComment> allow = read_directive(line, file, number, diagnostics);
    if (!allow) continue;
    std::uint32_t target = number + 1;
    while (target <= lines && comment_only(sources.line_text(file, target))) ++target;
    for (auto& [code, range] : allow->codes) allowed[target].push_back(code);
  }

  auto disabled = [&](const std::string& code) {
    return std::find(policy.disabled.begin(), policy.disabled.end(), code) != policy.disabled.end();
  };
  auto allowed_here = [&](const Diagnostic& d) {
    if (d.range.file != file || !d.range.valid() || d.range.line >= allowed.size()) return false;
    const std::vector<std::string>& codes = allowed[d.range.line];
    return std::find(codes.begin(), codes.end(), d.code) != codes.end();
  };

  std::vector<SilencedWarning> silenced;
  std::vector<Diagnostic>& list = diagnostics.mutable_all();
  std::vector<Diagnostic> kept;
  kept.reserve(list.size());
  for (Diagnostic& d : list) {
    if (d.severity != Severity::Warning) {
      kept.push_back(std::move(d));
    } else if (disabled(d.code)) {
      silenced.push_back({std::move(d), SilencedWarning::By::Flag});
    } else if (allowed_here(d)) {
      silenced.push_back({std::move(d), SilencedWarning::By::Comment});
    } else {
      if (policy.as_errors) {
        d.severity = Severity::Error;
        d.promoted = true;
      }
      kept.push_back(std::move(d));
    }
  }
  list = std::move(kept);
  std::stable_sort(silenced.begin(), silenced.end(), [](const auto& a, const auto& b) {
    const SourceRange& x = a.warning.range;
    const SourceRange& y = b.warning.range;
    return std::tie(x.file, x.line, x.column) < std::tie(y.file, y.line, y.column);
  });
  return silenced;
}

std::string_view silenced_by_name(SilencedWarning::By by) {
  return by == SilencedWarning::By::Flag ? "flag" : "comment";
}

}  // namespace huddle::diag
