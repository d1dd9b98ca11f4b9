#include "citylod/preprocess/CityModel.h"

namespace citylod {

struct TexturePool::Cache {
    std::mutex mutex;
    std::map<std::string, std::shared_ptr<Image>> images;
};

int TexturePool::add(TextureEntry entry) {
    if (!cache_) cache_ = std::make_shared<Cache>();
    if (!entry.encoded) byName_.emplace(entry.name, int(entries_.size()));
    entries_.push_back(std::move(entry));
    return int(entries_.size()) - 1;
}

int TexturePool::findFile(const std::string& name) const {
    const auto it = byName_.find(name);
    return it == byName_.end() ? -1 : it->second;
}

const Image& TexturePool::image(int index) const {
    static const Image kEmpty;
    if (index < 0 || std::size_t(index) >= entries_.size() || !cache_) return kEmpty;
    const TextureEntry& e = entries_[std::size_t(index)];
    if (!e.encoded && (!e.exists || e.path.empty())) return kEmpty;
    // Keyed by what the image is (file path, or the embedded bytes' address), so copies of the pool
    // that share the cache always find the right image.
    const std::string key = e.encoded ? "embedded:" + std::to_string(reinterpret_cast<std::uintptr_t>(e.encoded.get()))
                                      : "file:" + e.path.string();
    std::lock_guard lock(cache_->mutex);
    auto it = cache_->images.find(key);
    if (it != cache_->images.end()) return *it->second;
    // Decoding under the lock keeps each image decoded once; images are few and shared by many surfaces.
    auto img = std::make_shared<Image>();
    if (e.encoded) {
        if (auto decoded = decodeImage(std::span(*e.encoded), e.name, 4)) *img = std::move(*decoded);
    } else if (auto loaded = loadImage(e.path, 4)) {
        *img = std::move(*loaded);
    }
    return *cache_->images.emplace(key, std::move(img)).first->second;
}

std::size_t TexturePool::missingCount() const {
    std::size_t n = 0;
    for (const auto& e : entries_)
        if (!e.exists) ++n;
    return n;
}

std::size_t CityModel::surfaceCount() const {
    std::size_t n = 0;
    for (const auto& b : buildings) n += b.surfaces.size();
    return n;
}

std::size_t CityModel::triangleCount() const {
    std::size_t n = 0;
    for (const auto& b : buildings)
        for (const auto& s : b.surfaces) n += s.triangles.size();
    return n;
}

Box3 CityModel::bounds() const {
    Box3 box;
    for (const auto& b : buildings)
        for (const auto& s : b.surfaces)
            for (const auto& ring : s.rings)
                for (const auto& p : ring) box.extend(p);
    return box;
}

} // namespace citylod
