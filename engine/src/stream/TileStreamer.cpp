// TileStreamer: the contract is in citylod/engine/TileStreamer.h.
#include "citylod/engine/TileStreamer.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>

#if defined(__linux__)
#include <pthread.h>
#include <time.h>
#endif

namespace citylod {

TileStreamer::TileStreamer(std::size_t nodeCount, TileDecoder decoder, TileUploader& uploader,
                           const StreamerOptions& options)
    : decoder_(std::move(decoder)), uploader_(&uploader), options_(options), residency_(nodeCount, TileState::Unloaded),
      bytes_(nodeCount, 0), lastUsed_(nodeCount, 0), drawnFrame_(nodeCount, 0), inFlight_(nodeCount, 0),
      queuedFlag_(nodeCount, 0), refreshFlag_(nodeCount, 0) {
    decodeCoreShare_ = std::max(0.0, options_.decodeCoreShare);
    decodeDebtAt_ = std::chrono::steady_clock::now();
    residentList_.reserve(nodeCount);
    evictScratch_.reserve(nodeCount);
    oldQueue_.reserve(nodeCount);
    const unsigned n = std::max(1u, options_.workerThreads);
    workers_.reserve(n);
    for (unsigned i = 0; i < n; ++i) workers_.emplace_back([this](std::stop_token stop) { workerLoop(stop); });
}

TileStreamer::~TileStreamer() {
    for (auto& w : workers_) w.request_stop();
    wake_.notify_all();
    workers_.clear();  // joins
}

double TileStreamer::workerCpuSeconds() const {
    double seconds = 0.0;
#if defined(__linux__)
    for (const std::jthread& w : workers_) {
        clockid_t clock;
        timespec ts{};
        if (pthread_getcpuclockid(const_cast<std::jthread&>(w).native_handle(), &clock) == 0 && clock_gettime(clock, &ts) == 0)
            seconds += double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
    }
#endif
    return seconds;
}

void TileStreamer::setOptions(const StreamerOptions& options) {
    options_.uploadBudgetMs = options.uploadBudgetMs;
    options_.byteBudget = options.byteBudget;
    options_.decodeCoreShare = options.decodeCoreShare;
    {
        std::lock_guard lock(mutex_);
        payOffDecodeDebtLocked();
        decodeCoreShare_ = std::max(0.0, options.decodeCoreShare);
        if (decodeCoreShare_ == 0.0) decodeDebtSeconds_ = 0.0;
    }
    wake_.notify_all();  // a worker waiting on the old share looks again
}

namespace {
double threadCpuSeconds() {
#if defined(__linux__)
    timespec ts{};
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) == 0) return double(ts.tv_sec) + 1e-9 * double(ts.tv_nsec);
#endif
    return 0.0;
}
} // namespace

void TileStreamer::payOffDecodeDebtLocked() {
    const auto now = std::chrono::steady_clock::now();
    const double elapsed = std::chrono::duration<double>(now - decodeDebtAt_).count();
    decodeDebtSeconds_ = std::max(0.0, decodeDebtSeconds_ - decodeCoreShare_ * elapsed);
    decodeDebtAt_ = now;
}

bool TileStreamer::waitForDecodeAllowanceLocked(std::unique_lock<std::mutex>& lock, std::stop_token stop) {
    for (;;) {
        if (decodeCoreShare_ <= 0.0) return true;
        payOffDecodeDebtLocked();
        if (decodeDebtSeconds_ <= 0.0) return true;
        const auto until = decodeDebtAt_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                               std::chrono::duration<double>(decodeDebtSeconds_ / decodeCoreShare_));
        // Until the debt is paid off, the share changes (setOptions) or the streamer stops.
        wake_.wait_until(lock, stop, until, [this, share = decodeCoreShare_] { return decodeCoreShare_ != share; });
        if (stop.stop_requested()) return false;
    }
}

void TileStreamer::workerLoop(std::stop_token stop) {
#if defined(__linux__)
    // Named so that top, perf and gdb tell the decoders from the render thread and llvmpipe's threads.
    pthread_setname_np(pthread_self(), "citylod-decode");
#endif
    for (;;) {
        std::uint32_t node = 0;
        bool refresh = false;
        {
            std::unique_lock lock(mutex_);
            // Loads first; then refreshes, skipping the ones eviction cancelled.
            const auto ready = [&] {
                while (!refreshQueue_.empty() && refreshFlag_[refreshQueue_.front()] != 1) refreshQueue_.pop_front();
                return !queue_.empty() || !refreshQueue_.empty();
            };
            if (!wake_.wait(lock, stop, ready)) return;
            if (!waitForDecodeAllowanceLocked(lock, stop)) return;
            if (!ready()) continue;  // the queue was replaced while this worker waited
            if (!queue_.empty()) {
                node = queue_.front();
                queue_.pop_front();
                queuedFlag_[node] = 0;
                started_.push_back(node);
                ++decoding_;
            } else {
                node = refreshQueue_.front();
                refreshQueue_.pop_front();
                refresh = true;
                refreshFlag_[node] = 2;
                --refreshQueued_;
                ++refreshDecoding_;
            }
            inFlight_[node] = 1;
        }
        const double cpuBefore = threadCpuSeconds();
        Result<Scene> scene = decoder_(node);
        std::unique_ptr<PreparedTile> prepared;
        if (scene) {
            prepared = uploader_->prepare(node, *scene);
            if (prepared) scene = Scene{};  // its bytes now live in `prepared`
        }
        const double cpu = threadCpuSeconds() - cpuBefore;
        {
            std::lock_guard lock(mutex_);
            if (decodeCoreShare_ > 0.0) {
                payOffDecodeDebtLocked();
                decodeDebtSeconds_ += cpu;
            }
            if (refresh) --refreshDecoding_;
            else --decoding_;
            done_.push_back(Decoded{node, std::move(scene), std::move(prepared), refresh});
        }
    }
}

void TileStreamer::refresh(std::span<const std::uint32_t> nodes) {
    bool any = false;
    {
        std::lock_guard lock(mutex_);
        for (std::uint32_t n : nodes) {
            if (n >= residency_.size() || residency_[n] != TileState::Resident || inFlight_[n] || refreshFlag_[n]) continue;
            refreshFlag_[n] = 1;
            refreshQueue_.push_back(n);
            ++refreshQueued_;
            any = true;
        }
        countInFlightLocked();
    }
    if (any) wake_.notify_all();
}

void TileStreamer::countInFlightLocked() {
    std::uint32_t refreshLoads = 0, pendingRefresh = 0;
    for (const Decoded& d : done_) refreshLoads += d.refresh;
    for (const Decoded& d : pendingUpload_) pendingRefresh += d.refresh;
    stats_.queued = static_cast<std::uint32_t>(queue_.size());
    stats_.loadsInFlight = decoding_ + static_cast<std::uint32_t>(done_.size() + pendingUpload_.size()) - refreshLoads - pendingRefresh;
    stats_.refreshing = refreshQueued_ + refreshDecoding_ + refreshLoads + pendingRefresh;
}

void TileStreamer::markStartedLocked() {
    // Residency as the selector sees it: queued nodes stay Unloaded, nodes a worker took are Loading.
    for (std::uint32_t n : started_)
        if (inFlight_[n] && residency_[n] == TileState::Unloaded) residency_[n] = TileState::Loading;
    started_.clear();
}

void TileStreamer::beginFrame() {
    ++frame_;
    stats_.uploadedThisFrame = 0;
    stats_.uploadMsThisFrame = 0.0;
    {
        std::lock_guard lock(mutex_);
        doneScratch_.swap(done_);
        markStartedLocked();
    }
    for (Decoded& d : doneScratch_) pendingUpload_.push_back(std::move(d));
    doneScratch_.clear();

    // Loads before refreshes (a stable partition keeps each group's order).
    std::stable_partition(pendingUpload_.begin(), pendingUpload_.end(), [](const Decoded& d) { return !d.refresh; });
    using Clock = std::chrono::steady_clock;
    const auto start = Clock::now();
    while (!pendingUpload_.empty()) {
        const double spent = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
        if (stats_.uploadedThisFrame > 0 && spent >= options_.uploadBudgetMs) break;
        Decoded d = std::move(pendingUpload_.front());
        pendingUpload_.pop_front();
        uploadDecoded(d);
    }
    stats_.uploadMsThisFrame = std::chrono::duration<double, std::milli>(Clock::now() - start).count();
    stats_.residentTiles = static_cast<std::uint32_t>(residentList_.size());
    {
        std::lock_guard lock(mutex_);
        countInFlightLocked();
    }
}

void TileStreamer::uploadDecoded(Decoded& d) {
    if (d.refresh && residency_[d.node] != TileState::Resident) {  // evicted while it was re-decoded
        std::lock_guard lock(mutex_);
        inFlight_[d.node] = 0;
        refreshFlag_[d.node] = 0;
        return;
    }
    Result<std::size_t> bytes = d.prepared ? uploader_->uploadPrepared(d.node, std::move(d.prepared))
                                : d.scene  ? uploader_->upload(d.node, std::move(d.scene.value()))
                                           : Result<std::size_t>(d.scene.error());
    {
        std::lock_guard lock(mutex_);
        inFlight_[d.node] = 0;
        refreshFlag_[d.node] = 0;
    }
    ++stats_.uploadedThisFrame;
    if (d.refresh) {
        if (bytes) {
            stats_.residentBytes = stats_.residentBytes - bytes_[d.node] + *bytes;
            bytes_[d.node] = *bytes;
            ++stats_.refreshedTotal;
        } else {
            spdlog::warn("tile {}: refresh failed, the tile keeps what it had: {}", d.node, bytes.error().message);
        }
        return;
    }
    if (bytes) {
        residency_[d.node] = TileState::Resident;
        bytes_[d.node] = *bytes;
        lastUsed_[d.node] = frame_;
        residentList_.push_back(d.node);
        stats_.residentBytes += *bytes;
        ++stats_.uploadedTotal;
    } else {
        residency_[d.node] = TileState::Failed;
        ++stats_.failedTotal;
        failures_.push_back(bytes.error().message);
        spdlog::warn("tile {} failed, its parent stays drawn: {}", d.node, bytes.error().message);
    }
}

void TileStreamer::request(std::span<const LoadRequest> loads, std::span<const std::uint32_t> drawn) {
    for (std::uint32_t n : drawn) {
        lastUsed_[n] = frame_;
        drawnFrame_[n] = frame_;
    }
    {
        std::lock_guard lock(mutex_);
        // Cancellation: the new list replaces the old queue; queued nodes not asked for again are dropped
        // before any worker decoded them.
        oldQueue_.assign(queue_.begin(), queue_.end());
        for (std::uint32_t n : oldQueue_) queuedFlag_[n] = 0;
        queue_.clear();
        for (const LoadRequest& r : loads) {
            if (r.node >= residency_.size() || inFlight_[r.node] || queuedFlag_[r.node] ||
                residency_[r.node] != TileState::Unloaded)
                continue;
            queuedFlag_[r.node] = 1;
            queue_.push_back(r.node);
        }
        std::size_t kept = 0;
        for (std::uint32_t n : oldQueue_) kept += queuedFlag_[n];
        stats_.cancelledTotal += oldQueue_.size() - kept;
        countInFlightLocked();
        markStartedLocked();
    }
    if (!queue_.empty()) wake_.notify_all();
    evict();
}

void TileStreamer::evict() {
    if (stats_.residentBytes <= options_.byteBudget) return;
    evictScratch_.clear();
    for (std::uint32_t n : residentList_)
        if (drawnFrame_[n] != frame_) evictScratch_.push_back(n);
    std::sort(evictScratch_.begin(), evictScratch_.end(),
              [this](std::uint32_t a, std::uint32_t b) { return lastUsed_[a] < lastUsed_[b]; });
    for (std::uint32_t n : evictScratch_) {
        if (stats_.residentBytes <= options_.byteBudget) break;
        {
            std::lock_guard lock(mutex_);
            if (refreshFlag_[n] == 1) {  // queued, not started: cancel (the worker skips it)
                refreshFlag_[n] = 0;
                --refreshQueued_;
            }
        }
        uploader_->release(n);
        stats_.residentBytes -= bytes_[n];
        bytes_[n] = 0;
        residency_[n] = TileState::Unloaded;
        ++stats_.evictedTotal;
    }
    residentList_.erase(std::remove_if(residentList_.begin(), residentList_.end(),
                                       [this](std::uint32_t n) { return residency_[n] != TileState::Resident; }),
                        residentList_.end());
    stats_.residentTiles = static_cast<std::uint32_t>(residentList_.size());
}

} // namespace citylod
