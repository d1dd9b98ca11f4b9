// Named generalization operators for the HLOD build and the level policy parser (issue 6): the hook is
// HlodOptions::operators (Hlod.h); `citylod build --operator level2=morphology,...` fills it from text.

#include "citylod/preprocess/Generalize.h"
#include "citylod/preprocess/Simplify.h"

#include "generalize/AggregateOperator.h"
#include "generalize/CellBlockOperator.h"
#include "generalize/RoofPrimitives.h"
#include "generalize/SemanticOperator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace citylod {
namespace {

Error policyError(const std::string& entry, const std::string& why) {
    return makeError(ErrorCode::InvalidInput, "--operator: '" + entry + "': " + why);
}

Error specError(const std::string& spec, const std::string& why) {
    return makeError(ErrorCode::InvalidInput, "operator '" + spec + "': " + why);
}

NodeMesh unionOf(const OperatorInput& in) {
    NodeMesh merged;
    for (const NodeMesh* c : in.children)
        if (c) merged.append(*c);
    return merged;
}

std::size_t childTriangles(const OperatorInput& in) {
    std::size_t n = 0;
    for (const NodeMesh* c : in.children)
        if (c) n += c->triangleCount();
    return n;
}

// QEM post-processing (seed 000 §5: closing, then QEM) when the generalized mesh is over the level's
// budget: whole-mesh (a merged solid has no per-building pieces), welded by position. meshoptimizer's edge
// collapses do not promise a manifold result (thin walls fold into non-manifold edges), so the result is
// checked and, when it is not closed, QEM runs again with a doubled target, up to the unsimplified mesh.
// Closedness must be kept where the input had it ("closed where its input was"). When the children were
// open (most of Zurich's LoD2 buildings) it is still preferred, unless the unsimplified fallback would be
// more than 16x the budget: then the first result within the budget is taken. Zurich's voxel level 2 was
// 5.8 M triangles unsimplified (and its texture projection did not finish in 50 min); its morphology
// closing, 3.9x the budget, keeps the closed-or-unsimplified rule.
NodeMesh fitBudget(NodeMesh mesh, std::size_t budget, const HlodOptions& options, bool inputClosed) {
    const bool requireClosed = inputClosed || mesh.triangleCount() <= 16 * std::max<std::size_t>(budget, 12);
    for (std::size_t target = std::max<std::size_t>(budget, 12); target < mesh.triangleCount(); target *= 2) {
        SimplifyOptions so;
        so.targetTriangles = target;
        so.maxRelativeError = options.maxSimplifyError;
        so.lockBorders = true;
        so.perFeature = false;
        NodeMesh simplified = simplifyMesh(mesh, so).mesh;
        if (!requireClosed || checkMesh(simplified).closedAndOriented()) {
            mesh = std::move(simplified);
            break;
        }
    }
    optimizeForRendering(mesh);
    return mesh;
}

Result<Operator> makeBareOperator(const std::string& spec, int level, const HlodOptions& options,
                                  const GeneralizeContext& context) {
    const auto colon = spec.find(':');
    const std::string name = spec.substr(0, colon);
    const std::string parameter = colon == std::string::npos ? std::string() : spec.substr(colon + 1);
    if (name == "conflate+qem") {
        if (!parameter.empty()) return specError(spec, "conflate+qem takes no parameter");
        return defaultOperator(options);
    }
    if (name == "morphology") {
        double t = std::ldexp(1.0, std::max(0, level - 1));
        if (!parameter.empty()) {
            char* end = nullptr;
            t = std::strtod(parameter.c_str(), &end);
            if (end == parameter.c_str() || *end != '\0' || !(t > 0.0) || !std::isfinite(t))
                return specError(spec, "morphology's t must be a positive number of metres, e.g. morphology:2");
        }
        Operator op;
        std::ostringstream label;
        label << "morphology:" << t;
        op.name = label.str();
        op.apply = [t, options](const OperatorInput& in) -> Result<NodeMesh> {
            MorphologyOptions mo;
            mo.t = t;
            mo.gridStep = t / 2.0;  // E(t) two cells wide: 4x fewer cells and half the roof steps of t/4
            mo.maxCells = 16u << 20;
            const NodeMesh input = unionOf(in);
            auto closed = fastMorphology(input, MorphologyOp::Close, mo);
            if (!closed) return closed.error();
            const auto budget = std::size_t(std::floor(options.budgetRatio * double(childTriangles(in))));
            return fitBudget(std::move(*closed), budget, options, checkMesh(input).closedAndOriented());
        };
        return op;
    }
    if (name == "voxel") {
        double t = std::ldexp(1.0, std::max(0, level - 1));
        if (!parameter.empty()) {
            char* end = nullptr;
            t = std::strtod(parameter.c_str(), &end);
            if (end == parameter.c_str() || *end != '\0' || !(t > 0.0) || !std::isfinite(t))
                return specError(spec, "voxel's t must be a positive number of metres, e.g. voxel:4");
        }
        Operator op;
        std::ostringstream label;
        label << "voxel:" << t;
        op.name = label.str();
        op.apply = [t, options](const OperatorInput& in) -> Result<NodeMesh> {
            VoxelGeneralizeOptions vo;
            vo.t = t;
            const NodeMesh input = unionOf(in);
            auto blob = voxelGeneralize(input, vo);
            if (!blob) return blob.error();
            const auto budget = std::size_t(std::floor(options.budgetRatio * double(childTriangles(in))));
            return fitBudget(std::move(*blob), budget, options, checkMesh(input).closedAndOriented());
        };
        return op;
    }
    if (name == "hull") {
        if (!parameter.empty()) return specError(spec, "hull takes no parameter");
        Operator op;
        op.name = "hull";
        op.apply = [](const OperatorInput& in) -> Result<NodeMesh> {
            auto hulls = convexHulls(unionOf(in));
            if (!hulls) return hulls.error();
            optimizeForRendering(*hulls);
            return std::move(*hulls);
        };
        return op;
    }
    if (name == "cellblock") {
        if (!parameter.empty()) return specError(spec, "cellblock takes no parameter");
        if (!context.clustering) return specError(spec, "cellblock needs the clustering (road cells and building facts)");
        return generalize::cellBlockOperator(context, options);
    }
    if (name == "aggregate") {
        double p = 1.0;
        if (!parameter.empty()) {
            char* end = nullptr;
            p = std::strtod(parameter.c_str(), &end);
            if (end == parameter.c_str() || *end != '\0' || !(p > 0.0) || !std::isfinite(p))
                return specError(spec, "aggregate's closing distance must be a positive number of pixels, e.g. aggregate:1.5");
        }
        if (!context.clustering) return specError(spec, "aggregate needs the clustering (footprints, heights and landmarks)");
        return generalize::aggregateOperator(context, options, p);
    }
    if (name == "roof") {
        double g = std::ldexp(1.0, std::max(1, level));
        if (!parameter.empty()) {
            char* end = nullptr;
            g = std::strtod(parameter.c_str(), &end);
            if (end == parameter.c_str() || *end != '\0' || !(g > 0.0) || !std::isfinite(g))
                return specError(spec, "roof's generalisation distance must be a positive number of metres, e.g. roof:2");
        }
        return generalize::roofPrimitiveOperator(g);
    }
    if (name == "semantic") {
        double t = std::ldexp(1.0, std::max(0, level - 1));
        if (!parameter.empty()) {
            char* end = nullptr;
            t = std::strtod(parameter.c_str(), &end);
            if (end == parameter.c_str() || *end != '\0' || !(t > 0.0) || !std::isfinite(t))
                return specError(spec, "semantic's t must be a positive number of metres, e.g. semantic:0.5");
        }
        return generalize::semanticOperator(t, context.taxonomy ? *context.taxonomy : defaultTaxonomy(), options);
    }
    return specError(spec, "unknown operator '" + name + "' (conflate+qem, morphology[:t], voxel[:t], hull, cellblock, aggregate[:p], roof[:g], semantic[:t])");
}

} // namespace

Result<Operator> makeNamedOperator(const std::string& spec, int level, const HlodOptions& options,
                                   const GeneralizeContext& context) {
    auto op = makeBareOperator(spec, level, options, context);
    // The default keeps its children's textures; `aggregate` projects onto its prisms itself, before it
    // appends its landmarks (which keep their own textures).
    if (!op || !context.projectTextures || op->name == defaultOperator(options).name || op->name.rfind("aggregate:", 0) == 0)
        return op;
    // Every generalizing operator's output takes its appearance from the children it replaces.
    op->apply = [inner = std::move(op->apply)](const OperatorInput& in) -> Result<NodeMesh> {
        auto mesh = inner(in);
        if (mesh) projectAppearance(unionOf(in), *mesh);
        return mesh;
    };
    return op;
}

Result<std::map<int, Operator>> parseOperatorPolicy(const std::string& policy, const HlodOptions& options,
                                                    const GeneralizeContext& context) {
    std::map<int, Operator> ops;
    std::map<int, std::string> upward;  // "levelN+=op": from level N to the top, unless a level is named alone
    // The top level: the clustering's, when known (so an upward entry builds one operator per real level).
    const int top = context.clustering && context.clustering->tree.levels > 0 ? context.clustering->tree.levels - 1 : 64;
    std::size_t start = 0;
    while (start <= policy.size()) {
        const std::size_t comma = std::min(policy.find(',', start), policy.size());
        const std::string entry = policy.substr(start, comma - start);
        start = comma + 1;
        if (entry.empty()) {
            if (comma >= policy.size()) break;
            return policyError(policy, "empty entry");
        }
        const auto eq = entry.find('=');
        if (eq == std::string::npos) return policyError(entry, "expected levelN=operator or levelN+=operator");
        std::string levelText = entry.substr(0, eq);
        if (levelText.rfind("level", 0) == 0) levelText = levelText.substr(5);
        const bool up = !levelText.empty() && levelText.back() == '+';
        if (up) levelText.pop_back();
        char* end = nullptr;
        const long level = std::strtol(levelText.c_str(), &end, 10);
        if (levelText.empty() || *end != '\0' || level < 1 || level > 64)
            return policyError(entry, "the level must be an integer >= 1 (level 0 are the buildings themselves)");
        if (up) {
            if (!upward.empty()) return policyError(entry, "only one levelN+ entry is allowed");
            upward.emplace(int(level), entry.substr(eq + 1));
            continue;
        }
        if (ops.count(int(level))) return policyError(entry, "level " + std::to_string(level) + " is given twice");
        auto op = makeNamedOperator(entry.substr(eq + 1), int(level), options, context);
        if (!op) return policyError(entry, op.error().message);
        ops.emplace(int(level), std::move(*op));
    }
    for (const auto& [from, spec] : upward) {
        // Checked once even when the tree has no level at or above `from`.
        auto first = makeNamedOperator(spec, from, options, context);
        if (!first) return policyError("level" + std::to_string(from) + "+=" + spec, first.error().message);
        for (int level = from; level <= std::max(from, top); ++level) {
            if (ops.count(level)) continue;
            if (level == from) {
                ops.emplace(level, std::move(*first));
                continue;
            }
            auto op = makeNamedOperator(spec, level, options, context);
            if (!op) return policyError("level" + std::to_string(from) + "+=" + spec, op.error().message);
            ops.emplace(level, std::move(*op));
        }
    }
    return ops;
}

} // namespace citylod
