// Writing output files safely: to a temporary name in the same directory, then
// renamed over the target, so that a failed or interrupted run leaves an earlier
// output intact and never a partial file.
#pragma once

#include <string>
#include <vector>

namespace gapps {

struct OutputFile {
  std::string path;
  std::string content;
};

// Writes all files or none: every file goes to its temporary name first, and
// only when all are written are they renamed into place. Creates `dir`s as
// needed. Returns an error message, empty on success.
std::string writeFilesAtomically(const std::vector<OutputFile>& files);

}  // namespace gapps
