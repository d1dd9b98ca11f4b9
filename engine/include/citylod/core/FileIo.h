#pragma once
// Whole-file reads and atomic writes. Every file citylod writes goes through writeFileAtomic (temp file in
// the same folder, then rename), so an interrupted job never leaves a truncated output behind.

#include "citylod/core/Result.h"

#include <cstdint>
#include <filesystem>
#include <span>
#include <string_view>
#include <vector>

namespace citylod {

Result<std::vector<std::uint8_t>> readFileBytes(const std::filesystem::path& path);
// How hard writeFileAtomic works to keep a finished file.
enum class WriteSync {
    // fsync before the rename: the file survives a power loss too (the default).
    Durable,
    // No fsync (~3x faster per small file here): a killed process still never leaves a half-written file
    // under the final name (the rename is atomic), but a power loss may. Only for files that are verified
    // before reuse, e.g. tiles, whose hashes a resumed build checks against its manifest.
    ProcessCrashSafe,
};

Result<void> writeFileAtomic(const std::filesystem::path& path, std::span<const std::uint8_t> bytes,
                             WriteSync sync = WriteSync::Durable);
Result<void> writeFileAtomic(const std::filesystem::path& path, std::string_view text,
                             WriteSync sync = WriteSync::Durable);

// Removes the temporary files writeFileAtomic leaves behind when a process is killed mid-write
// (".<name>.tmp<pid>_<n>" in `folder`, not recursive). Returns how many were removed. Call it before
// resuming work in a folder; finished files are never touched.
std::size_t removeStaleTemporaries(const std::filesystem::path& folder);

} // namespace citylod
