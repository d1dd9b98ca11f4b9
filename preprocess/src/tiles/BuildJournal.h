#pragma once
// Internal: the build's progress journal. One line per finished node, appended (and flushed) right after
// the node's GLB is renamed into place, so a killed build loses no finished node; the JSON manifest
// (build-manifest.json) is written atomically only at the end. A line torn by the kill, or a journal
// written for other inputs or options (another fingerprint), is ignored on load.

#include "citylod/core/Result.h"

#include <cstdio>
#include <filesystem>
#include <map>
#include <string>

namespace citylod::tiles {

struct ManifestEntry {
    std::string hash;       // hashHex of the GLB
    std::size_t bytes = 0;
    double error = 0.0;     // measured geometric error (before the monotonic pass)
};

class BuildJournal {
public:
    BuildJournal() = default;
    BuildJournal(const BuildJournal&) = delete;
    BuildJournal& operator=(const BuildJournal&) = delete;
    ~BuildJournal();

    // Adds the complete entries of the journal at `path` written under `fingerprint` to `entries`
    // (later lines win); returns how many it read. A missing or foreign journal adds nothing.
    static std::size_t load(const std::filesystem::path& path, const std::string& fingerprint,
                            std::map<int, ManifestEntry>& entries);

    // Starts a journal: appends when `keep` and the file is one of this fingerprint, else starts it anew.
    Result<void> open(const std::filesystem::path& path, const std::string& fingerprint, bool keep);
    // One line, flushed to the OS (no fsync: a killed process loses nothing, see FileIo.h WriteSync).
    Result<void> append(int node, const ManifestEntry& entry);
    // Closes and deletes the journal (the final manifest holds everything).
    void finish();

private:
    std::filesystem::path path_;
    std::FILE* file_ = nullptr;
};

} // namespace citylod::tiles
