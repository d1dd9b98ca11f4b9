#pragma once
// Result<T>: a value or an Error. Every fallible call in citylod returns one instead of throwing across
// library boundaries, so the CLI can turn any failure into one clear line and a non-zero exit.

#include <cassert>
#include <string>
#include <utility>
#include <variant>

namespace citylod {

enum class ErrorCode {
    NotFound,      // a file or named resource does not exist
    InvalidInput,  // the input exists but is malformed (wrong format, truncated, out-of-range data)
    Unsupported,   // valid input using a feature citylod does not implement (e.g. Draco)
    Io,            // reading or writing failed for a reason outside the input's content
    Platform,      // no suitable window system / GL context could be created
    Gl,            // a GL object could not be created (shader compile error, incomplete framebuffer)
    Internal,      // a bug: an invariant did not hold
};

const char* toString(ErrorCode code);

// message is complete on its own: it names the file, the place in it and the reason,
// e.g. "railway.glb: accessor 12: range 0..4096 exceeds bufferView 3 (2048 bytes)".
struct Error {
    ErrorCode code = ErrorCode::Internal;
    std::string message;
};

template <class T> class [[nodiscard]] Result {
public:
    Result(T value) : state_(std::move(value)) {}
    Result(Error error) : state_(std::move(error)) {}

    bool ok() const { return state_.index() == 0; }
    explicit operator bool() const { return ok(); }

    T& value() & { assert(ok()); return std::get<0>(state_); }
    const T& value() const& { assert(ok()); return std::get<0>(state_); }
    T&& value() && { assert(ok()); return std::get<0>(std::move(state_)); }
    T* operator->() { return &value(); }
    const T* operator->() const { return &value(); }
    T& operator*() & { return value(); }
    const T& operator*() const& { return value(); }

    const Error& error() const { assert(!ok()); return std::get<1>(state_); }

private:
    std::variant<T, Error> state_;
};

template <> class [[nodiscard]] Result<void> {
public:
    Result() = default;
    Result(Error error) : error_(std::move(error)), ok_(false) {}
    bool ok() const { return ok_; }
    explicit operator bool() const { return ok_; }
    const Error& error() const { assert(!ok_); return error_; }

private:
    Error error_;
    bool ok_ = true;
};

inline Error makeError(ErrorCode code, std::string message) { return Error{code, std::move(message)}; }

} // namespace citylod
