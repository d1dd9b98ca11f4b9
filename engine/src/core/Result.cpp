#include "citylod/core/Result.h"

namespace citylod {

const char* toString(ErrorCode code) {
    switch (code) {
    case ErrorCode::NotFound: return "not found";
    case ErrorCode::InvalidInput: return "invalid input";
    case ErrorCode::Unsupported: return "unsupported";
    case ErrorCode::Io: return "I/O error";
    case ErrorCode::Platform: return "platform";
    case ErrorCode::Gl: return "OpenGL";
    case ErrorCode::Internal: return "internal error";
    }
    return "error";
}

} // namespace citylod
