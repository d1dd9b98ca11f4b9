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

} // namespace citylod::test
