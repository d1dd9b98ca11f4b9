#include "citylod/core/FileIo.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>

#include <unistd.h>

namespace citylod {

namespace fs = std::filesystem;

Result<std::vector<std::uint8_t>> readFileBytes(const fs::path& path) {
    std::error_code ec;
    if (!fs::exists(path, ec)) return makeError(ErrorCode::NotFound, path.string() + ": no such file");
    if (fs::is_directory(path, ec)) return makeError(ErrorCode::InvalidInput, path.string() + ": is a directory");
    std::ifstream in(path, std::ios::binary);
    if (!in) return makeError(ErrorCode::Io, path.string() + ": cannot open: " + std::strerror(errno));
    in.seekg(0, std::ios::end);
    const std::streamoff size = in.tellg();
    if (size < 0) return makeError(ErrorCode::Io, path.string() + ": cannot determine size");
    in.seekg(0, std::ios::beg);
    std::vector<std::uint8_t> bytes(static_cast<std::size_t>(size));
    if (size > 0 && !in.read(reinterpret_cast<char*>(bytes.data()), size))
        return makeError(ErrorCode::Io, path.string() + ": read failed");
    return bytes;
}

Result<void> writeFileAtomic(const fs::path& path, std::span<const std::uint8_t> bytes, WriteSync sync) {
    std::error_code ec;
    const fs::path parent = path.has_parent_path() ? path.parent_path() : fs::path(".");
    fs::create_directories(parent, ec);
    if (ec) return makeError(ErrorCode::Io, parent.string() + ": cannot create folder: " + ec.message());

    // Unique temp name in the same folder so the rename stays on one file system and is atomic.
    std::random_device rd;
    const fs::path tmp = parent / ("." + path.filename().string() + ".tmp" + std::to_string(::getpid()) + "_" +
                                   std::to_string(rd()));
    {
        std::FILE* f = std::fopen(tmp.c_str(), "wb");
        if (!f) return makeError(ErrorCode::Io, tmp.string() + ": cannot create: " + std::strerror(errno));
        const bool okWrite = bytes.empty() || std::fwrite(bytes.data(), 1, bytes.size(), f) == bytes.size();
        const bool okFlush = std::fflush(f) == 0 && (sync == WriteSync::ProcessCrashSafe || ::fsync(::fileno(f)) == 0);
        const bool okClose = std::fclose(f) == 0;
        if (!okWrite || !okFlush || !okClose) {
            fs::remove(tmp, ec);
            return makeError(ErrorCode::Io, path.string() + ": write failed: " + std::strerror(errno));
        }
    }
    fs::rename(tmp, path, ec);
    if (ec) {
        std::error_code ignore;
        fs::remove(tmp, ignore);
        return makeError(ErrorCode::Io, path.string() + ": cannot rename temporary file: " + ec.message());
    }
    return {};
}

std::size_t removeStaleTemporaries(const fs::path& folder) {
    std::size_t removed = 0;
    std::error_code ec;
    for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
        const std::string name = it->path().filename().string();
        const auto tmp = name.rfind(".tmp");
        if (name.size() < 6 || name[0] != '.' || tmp == std::string::npos || tmp == 0) continue;
        // ".tmp<pid>_<random>": digits, one underscore, digits.
        const std::string tail = name.substr(tmp + 4);
        const auto us = tail.find('_');
        auto digits = [](const std::string& t) { return !t.empty() && t.find_first_not_of("0123456789") == std::string::npos; };
        if (us == std::string::npos || !digits(tail.substr(0, us)) || !digits(tail.substr(us + 1))) continue;
        std::error_code rm;
        if (it->is_regular_file(rm) && fs::remove(it->path(), rm)) ++removed;
    }
    return removed;
}

Result<void> writeFileAtomic(const fs::path& path, std::string_view text, WriteSync sync) {
    return writeFileAtomic(path, std::span(reinterpret_cast<const std::uint8_t*>(text.data()), text.size()), sync);
}

} // namespace citylod
