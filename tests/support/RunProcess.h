#pragma once
// Runs a program for end-to-end tests: captures stdout and stderr, enforces a time limit (a hang fails the
// test instead of blocking CI), and can add or remove environment variables.

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace citylod::test {

struct ProcessResult {
    int exitCode = -1;      // -1 when killed by a signal or the time limit
    int signal = 0;         // signal number when killed
    bool timedOut = false;
    bool killedByCondition = false;
    std::string out, err;
};

struct ProcessOptions {
    int timeoutSeconds = 300;
    // nullopt value: remove the variable from the child's environment.
    std::map<std::string, std::optional<std::string>> env;
    // Polled about every 50 ms while the child runs; true kills it (SIGKILL) and sets killedByCondition.
    // For tests that interrupt a job at a known point of its progress rather than after a guessed time.
    std::function<bool()> killWhen;
};

ProcessResult runProcess(const std::vector<std::string>& argv, const ProcessOptions& options = {});

// Options for a run that creates a GL context. Under the sanitizer build, Mesa's driver leaks a few bytes
// from a module it unloads at exit, which LeakSanitizer cannot attribute (so cannot suppress): such runs
// turn leak checking off; address and UB checks stay on, and runs without GL keep leak checking.
ProcessOptions glContextOptions(int timeoutSeconds = 300);

// Path of the citylod executable under test (CITYLOD_EXE).
std::string citylodExe();

// Non-empty lines of a text.
std::vector<std::string> lines(const std::string& text);

// The first `name` in a directory of $PATH (runProcess execs without a PATH search); empty when none.
std::string findOnPath(const std::string& name);

// The Khronos glTF validator (npm gltf-validator, installed by tools/run into <build>/npm) over every .glb
// directly in `folder`. `skipReason` is set (and nothing run) when Node.js or the validator is missing;
// otherwise `result` is the run: exit 0 and "invalid 0" when every file has zero errors, and its output
// names the first messages of each invalid file and "validated N" (N files).
struct GlbValidation {
    std::string skipReason;
    ProcessResult result;
};
GlbValidation validateGlbFolder(const std::string& folder);

} // namespace citylod::test
