#pragma once
// GPU time of a span of GL commands (GL_TIME_ELAPSED). A ring of queries lets the CPU read results a few
// frames late instead of stalling on the current frame.
// On Mesa llvmpipe the span covers command recording, not rasterisation (which runs on worker threads at
// flush time), so there the frame's wall time with glFinish is the honest cost; GPU time is reported anyway.

#include "GlObject.h"

#include <array>
#include <optional>

namespace citylod::gl {

class GpuTimer {
public:
    static constexpr int kRing = 4;
    static GpuTimer create();

    void begin();
    void end();
    // Milliseconds of the oldest finished span; nullopt if none is ready. wait=true blocks until ready.
    std::optional<double> collect(bool wait = false);

private:
    std::array<GlObject<deleteQuery>, kRing> queries_;
    std::array<bool, kRing> pending_{};
    int next_ = 0;       // slot begin() uses next
    int oldest_ = 0;     // slot collect() reads next
    bool active_ = false;
    bool first_ = true;  // llvmpipe reports a bogus first span (start time 0); it is discarded
};

} // namespace citylod::gl
