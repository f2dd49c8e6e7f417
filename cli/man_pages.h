// The man pages, made from the same text as --help (command.cpp), so the two never disagree:
// huddle(1) lists the commands, huddle-NAME(1) is `huddle NAME --help` set in roff. The build
// writes them with `huddle --man-pages DIR` and `cmake --install` puts them in share/man/man1.
#pragma once

#include <string>

#include "cli/command.h"

namespace huddle::cli {

std::string main_man_page();
std::string command_man_page(const Command& command);

// Writes huddle.1 and huddle-NAME.1 of every command into `dir` (created when missing).
// Returns false with `error` set when a file cannot be written.
bool write_man_pages(const std::string& dir, std::string& error);

}  // namespace huddle::cli
