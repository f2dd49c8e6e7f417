// Where huddle's own files are: the viewer, the example playbooks, the docs. Installed
// (`cmake --install`, or the Debian package), they are in PREFIX/share/huddle beside
// PREFIX/bin/huddle, found from the executable's own path; run from its build tree, they are in
// the source tree it was built from (only there: a copy elsewhere never reads a source tree).
// So `huddle serve` works from any folder either way.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace huddle::cli {

// The folder that holds web/ and plays/, or nullopt when neither place has them.
std::optional<std::filesystem::path> data_dir();

// The places data_dir() looks, in order, for messages that say where huddle looked.
std::vector<std::filesystem::path> data_dir_candidates();

// An example playbook of plays/ by file name ("cmpack_legged.play"); empty when there is no
// data folder (the caller says so).
std::string example_playbook(const std::string& file_name);

// "looked in A and B": what to print when data_dir() found nothing.
std::string where_data_was_looked_for();

}  // namespace huddle::cli
