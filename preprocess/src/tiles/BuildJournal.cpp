// The build's append-only progress journal; see BuildJournal.h. Format: a header line
// "citylod-build-journal 1 <hash of the fingerprint>", then "<node> <hash> <bytes> <error>\n" per node.

#include "BuildJournal.h"

#include "citylod/preprocess/Build.h"

#include <cerrno>
#include <cinttypes>
#include <cstring>
#include <fstream>
#include <span>
#include <sstream>

namespace citylod::tiles {

namespace {
std::string headerFor(const std::string& fingerprint) {
    return "citylod-build-journal 1 " +
           hashHex(std::span(reinterpret_cast<const std::uint8_t*>(fingerprint.data()), fingerprint.size()));
}
} // namespace

BuildJournal::~BuildJournal() {
    if (file_) std::fclose(file_);
}

std::size_t BuildJournal::load(const std::filesystem::path& path, const std::string& fingerprint,
                               std::map<int, ManifestEntry>& entries) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return 0;
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    std::size_t start = text.find('\n');
    if (start == std::string::npos || text.substr(0, start) != headerFor(fingerprint)) return 0;
    std::size_t count = 0;
    for (++start; start < text.size();) {
        const std::size_t end = text.find('\n', start);
        if (end == std::string::npos) break;  // torn last line: the kill came mid-write
        std::istringstream line(text.substr(start, end - start));
        start = end + 1;
        int node = -1;
        ManifestEntry e;
        if (line >> node >> e.hash >> e.bytes >> e.error && node >= 0 && e.hash.size() == 16) {
            entries[node] = e;
            ++count;
        }
    }
    return count;
}

Result<void> BuildJournal::open(const std::filesystem::path& path, const std::string& fingerprint, bool keep) {
    path_ = path;
    bool append = false;
    if (keep) {
        std::ifstream in(path, std::ios::binary);
        std::string first;
        append = in && std::getline(in, first) && first == headerFor(fingerprint);
    }
    file_ = std::fopen(path.c_str(), append ? "ab" : "wb");
    if (!file_) return makeError(ErrorCode::Io, path.string() + ": cannot open the build journal: " + std::strerror(errno));
    if (!append) {
        const std::string header = headerFor(fingerprint) + "\n";
        if (std::fwrite(header.data(), 1, header.size(), file_) != header.size() || std::fflush(file_) != 0)
            return makeError(ErrorCode::Io, path.string() + ": cannot write the build journal: " + std::strerror(errno));
    }
    return {};
}

Result<void> BuildJournal::append(int node, const ManifestEntry& entry) {
    if (!file_) return makeError(ErrorCode::Internal, "build journal: append before open");
    char buf[128];
    const int n = std::snprintf(buf, sizeof buf, "%d %s %zu %.17g\n", node, entry.hash.c_str(), entry.bytes, entry.error);
    if (n <= 0 || std::size_t(n) >= sizeof buf || std::fwrite(buf, 1, std::size_t(n), file_) != std::size_t(n) ||
        std::fflush(file_) != 0)
        return makeError(ErrorCode::Io, path_.string() + ": cannot append to the build journal: " + std::strerror(errno));
    return {};
}

void BuildJournal::finish() {
    if (file_) std::fclose(file_);
    file_ = nullptr;
    std::error_code ec;
    std::filesystem::remove(path_, ec);
}

} // namespace citylod::tiles
