// TileStreamer without GL: a fake uploader counts bytes, fake decoders fail, block or make content of a
// known size. Covers the byte budget under random load, keep-drawn eviction, cancellation before
// decoding, failed tiles that keep frames going, and the file decoder on a generated tileset.
#include "TestTileset.h"
#include "citylod/core/Tileset.h"
#include "citylod/engine/LodSelector.h"
#include "citylod/engine/TileStreamer.h"
#include "citylod/engine/TilesetView.h"
#include "test_lod_fakes.h"

#include <gtest/gtest.h>

#include <array>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <ctime>
#include <filesystem>
#include <map>
#include <mutex>
#include <random>
#include <set>
#include <thread>

using namespace citylod;
using namespace citylod::test;

namespace {

// A scene whose size encodes the node: (node % 7 + 1) * 100 triangles.
Scene fakeScene(std::uint32_t node) {
    Scene s;
    MeshPrimitive p;
    const std::uint32_t triangles = (node % 7 + 1) * 100;
    p.positions.assign(3, glm::vec3(0.0f));
    p.normals.assign(3, glm::vec3(0, 0, 1));
    for (std::uint32_t t = 0; t < triangles; ++t) p.indices.insert(p.indices.end(), {0u, 1u, 2u});
    s.primitives.push_back(std::move(p));
    return s;
}

class FakeUploader final : public TileUploader {
public:
    Result<std::size_t> upload(std::uint32_t node, Scene&& scene) override {
        EXPECT_EQ(live.count(node), 0u) << "node " << node << " uploaded twice";
        const std::size_t bytes = scene.triangleCount() * 36;
        live[node] = bytes;
        ++uploads;
        return bytes;
    }
    void release(std::uint32_t node) override {
        EXPECT_EQ(live.count(node), 1u) << "node " << node << " released but not resident";
        live.erase(node);
    }
    std::size_t liveBytes() const {
        std::size_t b = 0;
        for (const auto& [n, bytes] : live) b += bytes;
        return b;
    }
    std::map<std::uint32_t, std::size_t> live;
    int uploads = 0;
};

// Runs frames until the streamer is idle (or a time limit), asking again for `wanted` while unloaded as a
// selector would; returns false on timeout.
bool drain(TileStreamer& s, const std::vector<LoadRequest>& wanted = {}) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    std::vector<LoadRequest> still;
    while (std::chrono::steady_clock::now() < end) {
        s.beginFrame();
        still.clear();
        for (const LoadRequest& r : wanted)
            if (s.residency()[r.node] == TileState::Unloaded) still.push_back(r);
        s.request(still, {});
        if (s.idle()) return true;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    return false;
}

} // namespace

TEST(TileStreamer, ByteBudgetHoldsUnderRandomRequestSets) {
    constexpr std::uint32_t kNodes = 400;
    FakeUploader up;
    StreamerOptions o;
    o.byteBudget = 60 * 36 * 700;  // room for roughly 100 average tiles
    o.uploadBudgetMs = 0.5;
    TileStreamer s(kNodes, [](std::uint32_t n) -> Result<Scene> { return fakeScene(n); }, up, o);
    std::mt19937 rng(42);
    std::uniform_int_distribution<std::uint32_t> node(0, kNodes - 1);
    std::vector<LoadRequest> loads;
    std::vector<std::uint32_t> drawn, wanted;
    for (int frame = 0; frame < 4000; ++frame) {
        s.beginFrame();
        // A random, slowly changing request set (a selector re-asks every frame for what it still wants;
        // duplicates included to check they are ignored) and a random draw set among resident nodes
        // (now and then larger than the budget allows, to exercise keep-drawn).
        if (wanted.size() < 12 || rng() % 4 == 0) {
            if (wanted.size() >= 12) wanted.erase(wanted.begin() + std::ptrdiff_t(rng() % wanted.size()));
            wanted.push_back(node(rng));
        }
        loads.clear();
        drawn.clear();
        for (std::uint32_t n : wanted)
            if (s.residency()[n] == TileState::Unloaded) loads.push_back({n, LoadReason::Wanted, double(rng() % 500), 1.0});
        if (!loads.empty()) loads.push_back(loads.front());
        const int draws = (frame % 500 < 20) ? 400 : int(rng() % 60);
        for (int i = 0; i < draws; ++i) {
            const std::uint32_t n = node(rng);
            if (s.residency()[n] == TileState::Resident && std::find(drawn.begin(), drawn.end(), n) == drawn.end())
                drawn.push_back(n);
        }
        s.request(loads, drawn);

        ASSERT_EQ(s.stats().residentBytes, up.liveBytes()) << "frame " << frame;
        for (std::uint32_t n : drawn) ASSERT_EQ(s.residency()[n], TileState::Resident) << "drawn node evicted, frame " << frame;
        if (s.stats().residentBytes > o.byteBudget) {
            // Over budget only when what is drawn this frame does not fit: then only drawn tiles remain.
            std::size_t drawnBytes = 0;
            for (std::uint32_t n : drawn) drawnBytes += s.nodeBytes(n);
            ASSERT_EQ(s.stats().residentBytes, drawnBytes) << "frame " << frame;
            ASSERT_GT(drawnBytes, o.byteBudget);
        }
        std::size_t resident = 0;
        for (std::uint32_t n = 0; n < kNodes; ++n) resident += s.residency()[n] == TileState::Resident;
        ASSERT_EQ(resident, up.live.size());
        if (frame % 8 == 0) std::this_thread::sleep_for(std::chrono::microseconds(200));
    }
    EXPECT_GT(up.uploads, 500);
    EXPECT_GT(s.stats().evictedTotal, 100u);
    ASSERT_TRUE(drain(s));
    EXPECT_LE(s.stats().residentBytes, o.byteBudget);
}

TEST(TileStreamer, SelectorDrawSetIsAlwaysResidentUnderTightBudget) {
    const LodTree tree = makeFakeCity({});
    FakeUploader up;
    StreamerOptions o;
    o.byteBudget = 200 * 36 * 400;
    TileStreamer s(tree.nodes.size(), [](std::uint32_t n) -> Result<Scene> { return fakeScene(n); }, up, o);
    LodSelector sel(tree);
    LodSelection out;
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    ViewState view;
    for (int frame = 0; frame < 1500; ++frame) {
        if (frame % 30 == 0) {
            view.eye = {u(rng) * 768.0, u(rng) * 768.0, 20.0 + u(rng) * 300.0};
            view.forward = glm::dvec3(u(rng) - 0.5, u(rng) - 0.5, -0.6);
        }
        s.beginFrame();
        sel.select(view, s.residency(), s.loadsInFlight(), out);
        s.request(out.loads, out.draw);
        for (std::uint32_t n : out.draw) ASSERT_EQ(up.live.count(n), 1u) << "drawn without content, frame " << frame;
        ASSERT_EQ(s.stats().residentBytes, up.liveBytes());
        if (s.stats().residentBytes > o.byteBudget) {
            ASSERT_EQ(up.live.size(), out.draw.size()) << "over budget with undrawn tiles resident, frame " << frame;
        }
        if (frame % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(300));
    }
    EXPECT_GT(s.stats().evictedTotal, 0u);
}

TEST(TileStreamer, StaleRequestsAreCancelledBeforeDecoding) {
    std::mutex m;
    std::condition_variable cv;
    bool open = false;
    std::vector<std::uint32_t> decoded;
    FakeUploader up;
    StreamerOptions o;
    o.workerThreads = 1;
    TileStreamer s(
        10,
        [&](std::uint32_t n) -> Result<Scene> {
            std::unique_lock lock(m);
            decoded.push_back(n);
            cv.wait(lock, [&] { return open; });
            return fakeScene(n);
        },
        up, o);
    const std::vector<LoadRequest> first{{1, LoadReason::Wanted, 9, 1}, {2, LoadReason::Wanted, 8, 1}, {3, LoadReason::Wanted, 7, 1}};
    s.beginFrame();
    s.request(first, {});
    // Wait until the single worker holds node 1 (blocked in the decoder).
    for (int i = 0; i < 2000; ++i) {
        {
            std::lock_guard lock(m);
            if (!decoded.empty()) break;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    s.beginFrame();
    EXPECT_EQ(s.residency()[1], TileState::Loading);
    EXPECT_EQ(s.residency()[2], TileState::Unloaded) << "queued nodes are reported Unloaded";
    EXPECT_EQ(s.loadsInFlight(), 1u);
    // The camera moved: only node 5 is wanted now (and node 1, being decoded, cannot be re-queued).
    const std::vector<LoadRequest> second{{5, LoadReason::Wanted, 9, 1}, {1, LoadReason::Wanted, 9, 1}};
    s.request(second, {});
    EXPECT_EQ(s.stats().cancelledTotal, 2u);
    {
        std::lock_guard lock(m);
        open = true;
    }
    cv.notify_all();
    ASSERT_TRUE(drain(s, second));
    std::lock_guard lock(m);
    EXPECT_EQ(decoded, (std::vector<std::uint32_t>{1, 5}));
    EXPECT_EQ(s.residency()[1], TileState::Resident);
    EXPECT_EQ(s.residency()[5], TileState::Resident);
    EXPECT_EQ(s.residency()[2], TileState::Unloaded);
    EXPECT_EQ(s.residency()[3], TileState::Unloaded);
}

namespace {
// Spins until this thread has used `ms` of CPU (its own clock, so a busy machine lengthens only the wall
// time), as a decoder of that cost would.
void burnThreadCpu(double ms) {
    const auto cpuNow = [] {
        timespec ts{};
        clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
        return 1e3 * double(ts.tv_sec) + 1e-6 * double(ts.tv_nsec);
    };
    const double start = cpuNow();
    while (cpuNow() - start < ms) {
    }
}
} // namespace

// Decode pacing (StreamerOptions::decodeCoreShare = 0.25): twelve tiles of 4 ms CPU each on two workers.
// Unpaced they would take about 24 ms of wall time (two cores busy). Paced, the first two start with no
// debt; then each finished tile owes 4 ms, paid off at 0.25 ms per ms, so the other 40 ms of CPU need at
// least 160 ms of wall time and the workers' average use stays near a quarter of a core. A slow or busy
// machine can only lengthen the wall time.
TEST(TileStreamer, DecodePacingHoldsTheWorkersToTheirShareOfACore) {
    FakeUploader up;
    StreamerOptions o;
    o.workerThreads = 2;
    o.decodeCoreShare = 0.25;
    TileStreamer s(
        12,
        [](std::uint32_t n) -> Result<Scene> {
            burnThreadCpu(4.0);
            return fakeScene(n);
        },
        up, o);
    std::vector<LoadRequest> all;
    for (std::uint32_t n = 0; n < 12; ++n) all.push_back({n, LoadReason::Wanted, 1.0f, 1});
    const auto start = std::chrono::steady_clock::now();
    s.beginFrame();
    s.request(all, {});
    ASSERT_TRUE(drain(s, all));
    const double wallMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    const double cpuMs = 1e3 * s.workerCpuSeconds();
    EXPECT_EQ(up.live.size(), 12u);
    EXPECT_GE(cpuMs, 48.0);
    EXPECT_GE(wallMs, 150.0) << "the workers used " << cpuMs << " ms of CPU";
    EXPECT_LT(cpuMs / wallMs, 0.4) << "the workers used " << cpuMs << " ms of CPU in " << wallMs << " ms";
}

// A worker waiting to pay off its debt stops at once with the streamer: one 4 ms tile at a share of 0.001
// owes 4 s.
TEST(TileStreamer, DecodePacingNeverHoldsUpShutdown) {
    FakeUploader up;
    StreamerOptions o;
    o.workerThreads = 1;
    o.decodeCoreShare = 0.001;
    auto s = std::make_unique<TileStreamer>(
        4,
        [](std::uint32_t n) -> Result<Scene> {
            burnThreadCpu(4.0);
            return fakeScene(n);
        },
        up, o);
    const std::vector<LoadRequest> two{{0, LoadReason::Wanted, 2.0f, 1}, {1, LoadReason::Wanted, 1.0f, 1}};
    for (int i = 0; i < 2000 && s->residency()[0] != TileState::Resident; ++i) {
        s->beginFrame();
        s->request(two, {});
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_EQ(s->residency()[0], TileState::Resident);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
    s->beginFrame();
    EXPECT_EQ(s->residency()[1], TileState::Unloaded) << "node 1 should wait for the debt of node 0";
    // Turning pacing off lets it through at once.
    StreamerOptions off = o;
    off.decodeCoreShare = 0.0;
    s->setOptions(off);
    ASSERT_TRUE(drain(*s, two));
    EXPECT_EQ(s->residency()[1], TileState::Resident);
    // And with a debt again, the destructor does not wait for it.
    s->setOptions(o);
    const std::vector<LoadRequest> more{{2, LoadReason::Wanted, 2.0f, 1}, {3, LoadReason::Wanted, 1.0f, 1}};
    for (int i = 0; i < 2000 && s->residency()[2] != TileState::Resident; ++i) {
        s->beginFrame();
        s->request(more, {});
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    const auto start = std::chrono::steady_clock::now();
    s.reset();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 1.0);
}

TEST(TileStreamer, UploadsRespectTheTimeBudget) {
    FakeUploader up;
    StreamerOptions o;
    o.uploadBudgetMs = 0.0;  // one upload per frame
    TileStreamer s(20, [](std::uint32_t n) -> Result<Scene> { return fakeScene(n); }, up, o);
    std::vector<LoadRequest> loads;
    for (std::uint32_t n = 0; n < 8; ++n) loads.push_back({n, LoadReason::Wanted, 1, 1});
    // Re-ask every frame (as the selector does) until all eight are decoded and waiting for upload.
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (std::chrono::steady_clock::now() < end && up.uploads == 0) {
        std::vector<LoadRequest> still;
        for (const LoadRequest& r : loads)
            if (s.residency()[r.node] == TileState::Unloaded) still.push_back(r);
        s.request(still, {});
        if (s.stats().queued == 0 && s.loadsInFlight() == 8) std::this_thread::sleep_for(std::chrono::milliseconds(20));
        s.beginFrame();
        EXPECT_LE(s.stats().uploadedThisFrame, 1u);
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    // Keep asking for what is not resident yet: a request set without them would cancel the queued ones
    // (on a slow run, e.g. under ASan, not all eight are decoded when the first upload happens).
    // Bounded by time, not frames: a frame loop that never sleeps can run out of frames while the workers
    // are still waiting for a core (an ASan build beside other tests once ended with 7 of 8 uploaded).
    int frames = 1;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!s.idle() && std::chrono::steady_clock::now() < deadline) {
        std::vector<LoadRequest> still;
        for (const LoadRequest& r : loads)
            if (s.residency()[r.node] == TileState::Unloaded) still.push_back(r);
        s.request(still, {});
        s.beginFrame();
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
        EXPECT_LE(s.stats().uploadedThisFrame, 1u);
        ++frames;
    }
    EXPECT_GE(frames, 8) << "one upload per frame with a zero budget";
    EXPECT_EQ(up.uploads, 8);
}

TEST(TileStreamer, FailedTileKeepsParentDrawnAndIsReportedOnce) {
    const LodTree tree = makeFakeCity({.blocksPerSide = 1, .quadDepth = 1});
    // Root 0 -> block 1 -> leaves 2..5. Leaf 2's content is corrupt.
    FakeUploader up;
    int calls2 = 0;
    TileStreamer s(
        tree.nodes.size(),
        [&](std::uint32_t n) -> Result<Scene> {
            if (n == 2) {
                ++calls2;
                return makeError(ErrorCode::InvalidInput, "tiles/2.glb: GLB header: length 999 exceeds file size 40");
            }
            return fakeScene(n);
        },
        up);
    LodSelector sel(tree, {.pixelThreshold = 1.0});  // refine everything
    LodSelection out;
    ViewState view;
    view.eye = {128, -300, 300};
    view.forward = glm::dvec3(128, 128, 0) - view.eye;
    for (int frame = 0; frame < 400; ++frame) {
        s.beginFrame();
        sel.select(view, s.residency(), s.loadsInFlight(), out);
        s.request(out.loads, out.draw);
        if (frame > 50 && out.loadCandidates == 0 && s.idle()) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    EXPECT_EQ(s.residency()[2], TileState::Failed);
    ASSERT_EQ(s.failures().size(), 1u);
    EXPECT_NE(s.failures()[0].find("tiles/2.glb"), std::string::npos);
    EXPECT_EQ(calls2, 1) << "a failed tile is never requested again";
    // Leaf 2's area stays covered: its parent is drawn, since one of its visible children never renders.
    const auto parent = static_cast<std::uint32_t>(tree.nodes[2].parent);
    EXPECT_NE(std::find(out.draw.begin(), out.draw.end(), parent), out.draw.end());
    EXPECT_EQ(std::find(out.draw.begin(), out.draw.end(), 3u), out.draw.end()) << "siblings withdrawn (REPLACE)";
    for (int frame = 0; frame < 20; ++frame) {
        s.beginFrame();
        sel.select(view, s.residency(), s.loadsInFlight(), out);
        s.request(out.loads, out.draw);
    }
    EXPECT_EQ(s.failures().size(), 1u);
}

TEST(TileStreamer, FileDecoderPlacesContentInTheWorldFrame) {
    const auto dir = std::filesystem::temp_directory_path() / "citylod-test-stream-decoder";
    std::filesystem::remove_all(dir);
    auto ts = writeTestTileset(dir, {.corruptLeaf = 5, .missingLeaf = 6});
    ASSERT_TRUE(ts.ok()) << ts.error().message;
    auto tree = readTileset(ts->tileset);
    ASSERT_TRUE(tree.ok()) << tree.error().message;
    const TileDecoder decode = makeFileTileDecoder(*tree);
    // Root: one box over the whole block, placed by the root transform; z-up applied exactly once.
    auto root = decode(tree->root);
    ASSERT_TRUE(root.ok()) << root.error().message;
    EXPECT_NEAR(root->bounds.min.x, ts->worldBounds.min.x, 1e-4);
    EXPECT_NEAR(root->bounds.max.y, ts->worldBounds.max.y, 1e-4);
    EXPECT_NEAR(root->bounds.min.z, ts->worldBounds.min.z, 1e-4);
    EXPECT_NEAR(root->bounds.max.z, ts->worldBounds.max.z, 1e-4);
    // Every leaf lands where the test tileset put it.
    int checked = 0;
    for (std::uint32_t i = 0; i < tree->nodes.size(); ++i) {
        const std::string uri = tree->nodes[i].contentUri;
        if (uri.rfind("tiles/L0_", 0) != 0) continue;
        const int leaf = std::stoi(uri.substr(9));
        auto s = decode(i);
        if (leaf == 5 || leaf == 6) {
            ASSERT_FALSE(s.ok());
            EXPECT_NE(s.error().message.find(uri.substr(6)), std::string::npos) << s.error().message;
            continue;
        }
        ASSERT_TRUE(s.ok()) << s.error().message;
        const Box3& want = ts->leafWorldBoxes[std::size_t(leaf)];
        EXPECT_NEAR(glm::length(s->bounds.min - want.min), 0.0, 1e-4) << uri;
        EXPECT_NEAR(glm::length(s->bounds.max - want.max), 0.0, 1e-4) << uri;
        ++checked;
    }
    EXPECT_EQ(checked, 14);
    std::filesystem::remove_all(dir);
}

TEST(TileStreamer, TransformSceneKeepsFrontFacesUnderMirroring) {
    Scene s;
    MeshPrimitive p;
    p.origin = {1000.0, 0.0, 0.0};
    p.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}};
    p.normals.assign(3, glm::vec3(0, 0, 1));
    p.indices = {0, 1, 2};
    s.primitives.push_back(p);
    glm::dmat4 mirror(1.0);
    mirror[0][0] = -1.0;  // x -> -x
    mirror[3] = glm::dvec4(5.0, 0.0, 0.0, 1.0);
    transformScene(s, mirror);
    const MeshPrimitive& q = s.primitives[0];
    EXPECT_DOUBLE_EQ(q.origin.x, -995.0);
    const glm::vec3 e1 = q.positions[q.indices[1]] - q.positions[q.indices[0]];
    const glm::vec3 e2 = q.positions[q.indices[2]] - q.positions[q.indices[0]];
    EXPECT_GT(glm::dot(glm::cross(e1, e2), q.normals[0]), 0.0f) << "winding must agree with the normal";
    EXPECT_DOUBLE_EQ(s.bounds.min.x, -996.0);
}

TEST(FlyThrough, StaysAboveEveryLeafBox) {
    const LodTree tree = makeFakeCity({});
    auto path = makeDefaultFlyThrough(tree);
    ASSERT_TRUE(path.ok()) << path.error().message;
    EXPECT_GT(path->duration(), 20.0);
    double lowest = 1e30, highest = -1e30;
    for (double t = path->startTime(); t <= path->endTime(); t += 0.05) {
        const Camera c = path->sample(t, Camera{});
        const double floor = heightAbove(tree, {c.eye.x, c.eye.y}, 0.0);
        ASSERT_GT(c.eye.z, floor) << "eye inside a building box at t = " << t;
        lowest = std::min(lowest, c.eye.z - floor);
        highest = std::max(highest, c.eye.z);
    }
    // A street-level pass (low over the roofs) and a bird's-eye pass (well above them).
    EXPECT_LT(lowest, 20.0);
    EXPECT_GT(highest, 300.0);
}

namespace {
// An uploader that does its CPU work in prepare(): records the thread each call runs on.
class PreparingUploader final : public TileUploader {
public:
    struct Prepared final : PreparedTile {
        std::size_t triangles = 0;
    };
    std::unique_ptr<PreparedTile> prepare(std::uint32_t, const Scene& scene) override {
        std::lock_guard lock(mutex);
        prepareThreads.insert(std::this_thread::get_id());
        auto p = std::make_unique<Prepared>();
        p->triangles = scene.triangleCount();
        return p;
    }
    Result<std::size_t> uploadPrepared(std::uint32_t node, std::unique_ptr<PreparedTile> prepared) override {
        uploadThreads.insert(std::this_thread::get_id());
        const auto* p = dynamic_cast<const Prepared*>(prepared.get());
        EXPECT_NE(p, nullptr) << "node " << node;
        return p ? p->triangles * 36 : 0;
    }
    Result<std::size_t> upload(std::uint32_t node, Scene&&) override {
        ADD_FAILURE() << "node " << node << ": the scene path was taken although prepare() returned a tile";
        return std::size_t(0);
    }
    void release(std::uint32_t) override {}
    std::mutex mutex;
    std::set<std::thread::id> prepareThreads, uploadThreads;
};
} // namespace

TEST(TileStreamer, PreparedTilesAreMadeOnWorkersAndUploadedOnTheRenderThread) {
    // The renderer's prepare() (interleaving, mip chains) must not run on the render thread: that is what
    // kept the 60,000-building district's root upload at 1.1 s of one frame.
    PreparingUploader up;
    TileStreamer s(10, [](std::uint32_t n) -> Result<Scene> { return fakeScene(n); }, up);
    std::vector<LoadRequest> loads;
    for (std::uint32_t n = 0; n < 6; ++n) loads.push_back({n, LoadReason::Wanted, 1, 1});
    ASSERT_TRUE(drain(s, loads));
    for (std::uint32_t n = 0; n < 6; ++n) {
        EXPECT_EQ(s.residency()[n], TileState::Resident) << n;
        EXPECT_EQ(s.nodeBytes(n), std::size_t((n % 7 + 1) * 100 * 36)) << "bytes come from the prepared tile";
    }
    EXPECT_FALSE(up.prepareThreads.empty());
    EXPECT_EQ(up.prepareThreads.count(std::this_thread::get_id()), 0u) << "prepare ran on the render thread";
    EXPECT_EQ(up.uploadThreads, std::set<std::thread::id>{std::this_thread::get_id()});
}

namespace {
// Counts uploads per node and allows uploading over a resident node (what a refresh does).
class RefreshUploader final : public TileUploader {
public:
    Result<std::size_t> upload(std::uint32_t node, Scene&& scene) override {
        ++uploads[node];
        live[node] = scene.triangleCount() * 36 + std::size_t(uploads[node]);  // bytes change with each copy
        return live[node];
    }
    void release(std::uint32_t node) override {
        EXPECT_EQ(live.count(node), 1u) << "node " << node << " released but not resident";
        live.erase(node);
    }
    std::map<std::uint32_t, std::size_t> live;
    std::map<std::uint32_t, int> uploads;
};
} // namespace

// refresh() re-decodes a resident node in place: it stays Resident (drawable) throughout, is not a load
// in flight, and its new copy replaces the old one with its own byte count. Non-resident nodes are ignored.
TEST(TileStreamer, RefreshReplacesAResidentTileInPlace) {
    std::array<std::atomic<int>, 4> decodes{};
    RefreshUploader up;
    TileStreamer s(
        4,
        [&](std::uint32_t n) -> Result<Scene> {
            ++decodes[n];
            return fakeScene(n);
        },
        up);
    const std::vector<LoadRequest> want{{1, LoadReason::Wanted, 9, 1}};
    ASSERT_TRUE(drain(s, want));
    ASSERT_EQ(s.residency()[1], TileState::Resident);
    const std::size_t before = s.stats().residentBytes;
    const std::vector<std::uint32_t> refresh{1, 3};
    s.refresh(refresh);
    EXPECT_EQ(s.stats().refreshing, 1u) << "node 3 is not resident: ignored";
    EXPECT_EQ(s.stats().loadsInFlight, 0u);
    EXPECT_FALSE(s.idle());
    const auto end = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (!s.idle() && std::chrono::steady_clock::now() < end) {
        s.beginFrame();
        EXPECT_EQ(s.residency()[1], TileState::Resident);
        EXPECT_EQ(s.stats().loadsInFlight, 0u);
        s.request({}, std::vector<std::uint32_t>{1});
        std::this_thread::sleep_for(std::chrono::milliseconds(1));
    }
    ASSERT_TRUE(s.idle());
    EXPECT_EQ(decodes[1].load(), 2);
    EXPECT_EQ(decodes[3].load(), 0);
    EXPECT_EQ(up.uploads[1], 2);
    EXPECT_EQ(s.stats().refreshedTotal, 1u);
    EXPECT_EQ(s.stats().uploadedTotal, 1u) << "a refresh is not a new load";
    EXPECT_EQ(s.stats().residentBytes, before + 1) << "the new copy's bytes replace the old one's";
    EXPECT_EQ(s.nodeBytes(1), up.live[1]);
}

// A node evicted while its refresh is queued or decoding drops the refresh: nothing is uploaded over a
// released tile and the streamer ends idle with the node unloaded.
TEST(TileStreamer, EvictionDropsARefresh) {
    RefreshUploader up;
    StreamerOptions o;
    o.byteBudget = 1000000;
    TileStreamer s(4, [&](std::uint32_t n) -> Result<Scene> { return fakeScene(n); }, up, o);
    const std::vector<LoadRequest> want{{1, LoadReason::Wanted, 9, 1}, {2, LoadReason::Wanted, 8, 1}};
    ASSERT_TRUE(drain(s, want));
    const std::vector<std::uint32_t> refresh{1};
    s.refresh(refresh);
    o.byteBudget = 1;  // only what is drawn this frame stays
    s.setOptions(o);
    s.request({}, std::vector<std::uint32_t>{2});
    EXPECT_EQ(s.residency()[1], TileState::Unloaded);
    ASSERT_TRUE(drain(s));
    EXPECT_EQ(s.residency()[1], TileState::Unloaded);
    EXPECT_EQ(up.live.count(1), 0u);
    EXPECT_EQ(up.uploads[1], 1);
    EXPECT_EQ(s.stats().refreshedTotal, 0u);
}
