#include "cli/man_pages.h"

#include <filesystem>
#include <string_view>

#include "compiler/diag/source.h"

namespace huddle::cli {
namespace {

constexpr std::string_view kManual = "Huddle manual";

// Text as roff shows it literally: backslashes and hyphens escaped, and a line that starts with
// a control character (`.` or `'`) protected by a zero-width escape.
std::string roff_escape(std::string_view text) {
  std::string out;
  bool line_start = true;
  for (const char c : text) {
    if (line_start && (c == '.' || c == '\'')) out += "\\&";
    if (c == '\\') {
      out += "\\e";
    } else if (c == '-') {
      out += "\\-";
    } else {
      out += c;
    }
    line_start = c == '\n';
  }
  return out;
}

std::string header(std::string_view title) {
  return ".TH " + std::string(title) + " 1 \"\" \"huddle " HUDDLE_VERSION "\" \"" +
         std::string(kManual) + "\"\n";
}

std::string upper(std::string_view text) {
  std::string out(text);
  for (char& c : out) {
    if (c >= 'a' && c <= 'z') c = static_cast<char>(c - 'a' + 'A');
  }
  return out;
}

}  // namespace

std::string main_man_page() {
  std::string page = header("HUDDLE");
  page += ".SH NAME\nhuddle \\- playbooks, simulated matches and a live server for robot teams\n";
  page += ".SH SYNOPSIS\n.B huddle\n.I COMMAND\n[\\fIARGS\\fR]\n";
  page +=
      ".SH DESCRIPTION\nOne executable, one command per task. "
      "\\fBhuddle COMMAND \\-\\-help\\fR tells more about one, as does its page.\n";
  page += ".SH COMMANDS\n";
  for (const Command& command : commands()) {
    page += ".TP\n.B " + roff_escape(command.name) + "\n" + roff_escape(command.summary) +
            " (\\fBhuddle\\-" + roff_escape(command.name) + "\\fR(1))\n";
  }
  page += ".SH OPTIONS\n.TP\n.B \\-\\-version\nthe version\n.TP\n.B \\-\\-help\nthe commands\n";
  page += ".SH SEE ALSO\n";
  for (const Command& command : commands()) {
    page += "\\fBhuddle\\-" + roff_escape(command.name) + "\\fR(1)";
    page += &command == &commands().back() ? "\n" : ",\n";
  }
  return page;
}

std::string command_man_page(const Command& command) {
  std::string page = header("HUDDLE-" + upper(command.name));
  page += ".SH NAME\nhuddle\\-" + roff_escape(command.name) + " \\- " +
          roff_escape(command.summary) + "\n";
  // The usage text: its synopsis (the lines up to the first blank one, without "usage: "),
  // then the rest as --help sets it, preformatted so that its columns stay aligned.
  std::string_view usage = command.usage;
  const std::size_t blank = usage.find("\n\n");
  std::string_view synopsis = usage.substr(0, blank);
  if (synopsis.starts_with("usage: ")) synopsis.remove_prefix(7);
  page += ".SH SYNOPSIS\n.nf\n" + roff_escape(synopsis) + "\n.fi\n";
  if (blank != std::string_view::npos) {
    page += ".SH DESCRIPTION\n.nf\n" + roff_escape(usage.substr(blank + 2)) + ".fi\n";
  }
  page += ".SH SEE ALSO\n\\fBhuddle\\fR(1)\n";
  return page;
}

bool write_man_pages(const std::string& dir, std::string& error) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) {
    error = "cannot create " + dir + ": " + ec.message();
    return false;
  }
  if (!diag::write_file_atomically(dir + "/huddle.1", main_man_page(), error)) return false;
  for (const Command& command : commands()) {
    const std::string path = dir + "/huddle-" + std::string(command.name) + ".1";
    if (!diag::write_file_atomically(path, command_man_page(command), error)) return false;
  }
  return true;
}

}  // namespace huddle::cli
