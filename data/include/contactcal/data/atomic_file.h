// Atomic writes: the text goes to a temporary file beside the target, is flushed, then renamed
// over it, so a failure never leaves half a file and never touches the previous version.
#pragma once

#include <filesystem>
#include <string>

namespace contactcal {

// Writes `content` to `path` atomically; throws Error (with the path and the system's reason)
// if the directory is missing, read-only or full.
void write_file_atomically(const std::filesystem::path& path, const std::string& content);

}  // namespace contactcal
