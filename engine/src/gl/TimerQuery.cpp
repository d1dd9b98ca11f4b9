#include "TimerQuery.h"

namespace citylod::gl {

GpuTimer GpuTimer::create() {
    GpuTimer t;
    std::array<GLuint, kRing> ids{};
    glCreateQueries(GL_TIME_ELAPSED, kRing, ids.data());
    for (int i = 0; i < kRing; ++i) t.queries_[std::size_t(i)] = GlObject<deleteQuery>(ids[std::size_t(i)]);
    return t;
}

void GpuTimer::begin() {
    if (active_) return;
    // Ring full: drop the oldest result rather than overwrite a pending query.
    if (pending_[std::size_t(next_)]) collect(true);
    glBeginQuery(GL_TIME_ELAPSED, queries_[std::size_t(next_)].id());
    active_ = true;
}

void GpuTimer::end() {
    if (!active_) return;
    glEndQuery(GL_TIME_ELAPSED);
    pending_[std::size_t(next_)] = true;
    next_ = (next_ + 1) % kRing;
    active_ = false;
}

std::optional<double> GpuTimer::collect(bool wait) {
    if (!pending_[std::size_t(oldest_)]) return std::nullopt;
    const GLuint id = queries_[std::size_t(oldest_)].id();
    GLint available = GL_FALSE;
    if (!wait) {
        glGetQueryObjectiv(id, GL_QUERY_RESULT_AVAILABLE, &available);
        if (!available) return std::nullopt;
    }
    GLuint64 ns = 0;
    glGetQueryObjectui64v(id, GL_QUERY_RESULT, &ns);
    pending_[std::size_t(oldest_)] = false;
    oldest_ = (oldest_ + 1) % kRing;
    if (first_) {
        first_ = false;
        return collect(wait);
    }
    return double(ns) * 1e-6;
}

} // namespace citylod::gl
