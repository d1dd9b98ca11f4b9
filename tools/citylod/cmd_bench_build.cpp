// citylod bench-build: preprocess scaling. For each district size, generates a procedural district and
// builds its tileset, each step in its own child process (so peak RSS is that step's own, from wait4),
// reports wall time per stage (generate; read, cluster and HLOD build as `citylod build` reports them),
// peak RSS and the scaling exponent b of time ~ a * buildings^b (least squares in log-log space).

#include "Commands.h"

#include "citylod/core/FileIo.h"
#include "citylod/engine/bench/Scaling.h"

#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <spdlog/spdlog.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <memory>
#include <regex>
#include <sstream>

extern char** environ;

namespace citylod::cli {

namespace {
namespace fs = std::filesystem;

struct BenchBuildOptions {
    std::vector<unsigned> buildings{1000, 4000, 16000, 60000};
    unsigned seed = 7;
    std::string out = "out/bench-build";
    int threads = 0;
    int textureSize = 256;
    int interiors = 8;
    bool keep = false;
};

struct ChildRun {
    double seconds = 0.0;
    double peakRssMiB = 0.0;
    std::string stdoutText;
};

// Runs argv with stdout to `log` (then read back), stderr inherited (progress stays visible).
Result<ChildRun> runChild(const std::vector<std::string>& args, const fs::path& log) {
    std::vector<std::string> a = args;
    std::vector<char*> argv;
    for (std::string& s : a) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    const std::string logPath = log.string();
    posix_spawn_file_actions_addopen(&actions, 1, logPath.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const auto start = std::chrono::steady_clock::now();
    pid_t pid = 0;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    if (rc != 0) return makeError(ErrorCode::Io, std::string("bench-build: cannot start ") + argv[0]);
    int status = 0;
    rusage usage{};
    if (wait4(pid, &status, 0, &usage) < 0) return makeError(ErrorCode::Io, "bench-build: wait4 failed");
    ChildRun r;
    r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    r.peakRssMiB = double(usage.ru_maxrss) / 1024.0;  // kilobytes on Linux
    std::ifstream in(log);
    std::stringstream ss;
    ss << in.rdbuf();
    r.stdoutText = ss.str();
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return makeError(ErrorCode::Io, "bench-build: `" + args[1] + (args.size() > 2 ? " " + args[2] : "") +
                                            "` failed (exit " + std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                                            "); its output is in " + logPath);
    return r;
}

struct SizeResult {
    unsigned buildings = 0;
    double generate = 0, read = 0, cluster = 0, build = 0, buildTotal = 0;
    double generateRssMiB = 0, buildRssMiB = 0;
    std::uint64_t nodes = 0;
};

Result<std::string> selfExe() {
    std::error_code ec;
    const fs::path p = fs::read_symlink("/proc/self/exe", ec);
    if (ec) return makeError(ErrorCode::Platform, "bench-build: cannot find this executable (/proc/self/exe): " + ec.message());
    return p.string();
}

std::string fmt(const char* f, double v) {
    char b[64];
    std::snprintf(b, sizeof b, f, v);
    return b;
}

Result<void> run(const BenchBuildOptions& o) {
    if (o.buildings.empty()) return makeError(ErrorCode::InvalidInput, "--buildings: at least one size");
    auto exe = selfExe();
    if (!exe) return exe.error();
    const fs::path out = o.out;
    std::error_code ec;
    fs::create_directories(out / "logs", ec);
    if (ec) return makeError(ErrorCode::Io, out.string() + ": cannot create folder: " + ec.message());

    // `citylod build` ends with "time: read R s, cluster C s, build B s (...), total T s".
    const std::regex timeLine(R"(time: read ([0-9.]+) s, cluster ([0-9.]+) s, build ([0-9.]+) s.*total ([0-9.]+) s)");
    const std::regex nodesLine(R"(buildings -> ([0-9]+) nodes)");
    std::vector<SizeResult> results;
    for (unsigned n : o.buildings) {
        const std::string tag = std::to_string(n);
        const fs::path city = out / ("city-" + tag), tiles = out / ("tiles-" + tag);
        fs::remove_all(tiles, ec);
        spdlog::info("bench-build: {} buildings: generating", n);
        auto gen = runChild({*exe, "-q", "generate", "-n", tag, "--seed", std::to_string(o.seed), "--texture-size",
                             std::to_string(o.textureSize), "--interiors", std::to_string(o.interiors), "--out", city.string()},
                            out / "logs" / ("generate-" + tag + ".log"));
        if (!gen) return gen.error();
        spdlog::info("bench-build: {} buildings: generated in {:.1f} s; building", n, gen->seconds);
        std::vector<std::string> args = {*exe, "build", (city / "city.json").string(), "--roads", (city / "roads.geojson").string(),
                                         "--out", tiles.string()};
        if (o.threads > 0) args.insert(args.end(), {"--threads", std::to_string(o.threads)});
        auto build = runChild(args, out / "logs" / ("build-" + tag + ".log"));
        if (!build) return build.error();
        std::smatch m;
        if (!std::regex_search(build->stdoutText, m, timeLine))
            return makeError(ErrorCode::Internal, "bench-build: no stage times in the output of `citylod build` (" +
                                                      (out / "logs" / ("build-" + tag + ".log")).string() + ")");
        SizeResult r;
        r.buildings = n;
        r.generate = gen->seconds;
        r.read = std::stod(m[1]);
        r.cluster = std::stod(m[2]);
        r.build = std::stod(m[3]);
        r.buildTotal = build->seconds;
        r.generateRssMiB = gen->peakRssMiB;
        r.buildRssMiB = build->peakRssMiB;
        if (std::regex_search(build->stdoutText, m, nodesLine)) r.nodes = std::stoull(m[1]);
        spdlog::info("bench-build: {} buildings: read {:.2f} s, cluster {:.2f} s, build {:.2f} s, peak RSS {:.0f} MiB", n,
                     r.read, r.cluster, r.build, r.buildRssMiB);
        results.push_back(r);
        if (!o.keep) {
            fs::remove_all(city, ec);
            fs::remove_all(tiles, ec);
        }
    }

    // Exponents per stage over the sizes (needs two distinct sizes; times of 0.00 s cannot be fitted).
    nlohmann::json j;
    j["command"] = "citylod bench-build";
    j["sizes"] = nlohmann::json::array();
    for (const SizeResult& r : results)
        j["sizes"].push_back({{"buildings", r.buildings}, {"nodes", r.nodes}, {"generate_s", r.generate}, {"read_s", r.read},
                              {"cluster_s", r.cluster}, {"build_s", r.build}, {"build_process_s", r.buildTotal},
                              {"generate_peak_rss_mib", r.generateRssMiB}, {"build_peak_rss_mib", r.buildRssMiB}});
    struct Stage {
        const char* name;
        double SizeResult::*field;
    };
    const Stage stages[] = {{"generate", &SizeResult::generate}, {"read", &SizeResult::read}, {"cluster", &SizeResult::cluster},
                            {"build", &SizeResult::build},       {"build_process", &SizeResult::buildTotal},
                            {"build_peak_rss", &SizeResult::buildRssMiB}};
    std::vector<double> x;
    for (const SizeResult& r : results) x.push_back(double(r.buildings));
    std::ostringstream md;
    md << "# citylod preprocess scaling\n\nEach size: `citylod generate -n N --seed " << o.seed << " --texture-size "
       << o.textureSize << " --interiors " << o.interiors << "` then `citylod build city.json --roads roads.geojson`"
       << (o.threads > 0 ? " --threads " + std::to_string(o.threads) : std::string()) << ", each in its own process.\n\n";
    md << "| buildings | nodes | generate s | read s | cluster s | HLOD build s | build process s | build peak RSS MiB |\n"
          "|---:|---:|---:|---:|---:|---:|---:|---:|\n";
    for (const SizeResult& r : results)
        md << "| " << r.buildings << " | " << r.nodes << " | " << fmt("%.2f", r.generate) << " | " << fmt("%.2f", r.read) << " | "
           << fmt("%.2f", r.cluster) << " | " << fmt("%.2f", r.build) << " | " << fmt("%.2f", r.buildTotal) << " | "
           << fmt("%.0f", r.buildRssMiB) << " |\n";
    md << "\n## Scaling exponents (time ~ a * buildings^b, least squares on log-log)\n\n| stage | b | r^2 |\n|---|---:|---:|\n";
    j["exponents"] = nlohmann::json::object();
    for (const Stage& s : stages) {
        std::vector<double> y;
        for (const SizeResult& r : results) y.push_back(r.*(s.field));
        auto fit = bench::fitPowerLaw(x, y);
        if (fit) {
            j["exponents"][s.name] = {{"b", fit->exponent}, {"a", fit->coefficient}, {"r2", fit->r2}};
            md << "| " << s.name << " | " << fmt("%.2f", fit->exponent) << " | " << fmt("%.3f", fit->r2) << " |\n";
        } else {
            j["exponents"][s.name] = nullptr;
            md << "| " << s.name << " | n/a (" << fit.error().message << ") | |\n";
        }
    }
    md << "\nb = 1 is linear in the number of buildings. Times are wall clock on this machine (shared cores: noisy).\n";
    if (auto w = writeFileAtomic(out / "report.json", j.dump(2) + "\n"); !w) return w;
    if (auto w = writeFileAtomic(out / "report.md", md.str()); !w) return w;
    std::printf("%s", md.str().c_str());
    std::printf("wrote %s\n", (out / "report.md").string().c_str());
    return {};
}
} // namespace

Command registerBenchBuild(CLI::App& app) {
    auto o = std::make_shared<BenchBuildOptions>();
    CLI::App* sub = app.add_subcommand("bench-build", "Preprocess scaling: generate and build districts of several sizes; "
                                                      "time per stage, peak RSS, scaling exponent");
    sub->add_option("--buildings", o->buildings, "District sizes, comma-separated")
        ->delimiter(',')->check(CLI::Range(1u, 5000000u))->capture_default_str();
    sub->add_option("--seed", o->seed, "Generator seed")->capture_default_str();
    sub->add_option("-o,--out", o->out, "Output folder: report.md, report.json, logs/")->capture_default_str();
    sub->add_option("--threads", o->threads, "Build threads (0: all cores)")->check(kNonNegative)->capture_default_str();
    sub->add_option("--texture-size", o->textureSize, "Generator texture size")->check(CLI::Range(16, 4096))->capture_default_str();
    sub->add_option("--interiors", o->interiors, "Generator buildings with interiors")->check(CLI::Range(0, 1000000))->capture_default_str();
    sub->add_flag("--keep", o->keep, "Keep the generated districts and tilesets (city-N/, tiles-N/)");
    return [o] { return run(*o); };
}

} // namespace citylod::cli
