#pragma once
// Files are written to "<name>.tmp" and renamed over the target only when complete, so an
// interrupted run never leaves a half-written output behind.

#include <filesystem>
#include <string>

namespace granflow {

// Writes `content` to `path` atomically (creating parent folders). Throws std::runtime_error
// naming the file and the cause in one line on any I/O failure ("no space left on device"),
// and leaves no temporary file behind.
void writeFileAtomically(const std::filesystem::path& path, const std::string& content);

// Renames a finished temporary file over its target (throws naming both on failure).
void commitTemporaryFile(const std::filesystem::path& temporary, const std::filesystem::path& path);

// The temporary name used for `path`.
std::filesystem::path temporaryPathFor(const std::filesystem::path& path);

std::string readFile(const std::filesystem::path& path);

// The cause of a failed write of `path`, in a few words, from `error_number` (errno after the
// failure) or, when that says nothing, from the free space of the file's device: "no space left
// on device", "disk quota exceeded", ...; "" when neither explains it.
std::string describeWriteFailure(const std::filesystem::path& path, int error_number);

}  // namespace granflow
