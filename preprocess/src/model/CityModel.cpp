#include "citylod/preprocess/CityModel.h"

namespace citylod {

int TexturePool::add(TextureEntry entry) {
    entries_.push_back(std::move(entry));
    return int(entries_.size()) - 1;
}

const Image& TexturePool::image(int index) const {
    static const Image kEmpty;
    if (index < 0 || std::size_t(index) >= entries_.size()) return kEmpty;
    auto it = cache_.find(index);
    if (it != cache_.end()) return *it->second;
    auto img = std::make_shared<Image>();
    const TextureEntry& e = entries_[std::size_t(index)];
    if (e.exists && !e.path.empty()) {
        auto loaded = loadImage(e.path, 4);
        if (loaded) *img = std::move(*loaded);
    }
    return *cache_.emplace(index, std::move(img)).first->second;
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
