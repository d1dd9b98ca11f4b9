// Least-squares power-law fit in log-log space (contract in citylod/engine/bench/Scaling.h).

#include "citylod/engine/bench/Scaling.h"

#include <cmath>
#include <string>
#include <vector>

namespace citylod::bench {

Result<PowerLawFit> fitPowerLaw(std::span<const double> x, std::span<const double> y) {
    if (x.size() != y.size()) return makeError(ErrorCode::InvalidInput, "fitPowerLaw: x and y differ in size");
    if (x.size() < 2) return makeError(ErrorCode::InvalidInput, "fitPowerLaw: at least two points are needed");
    std::vector<double> lx, ly;
    for (std::size_t i = 0; i < x.size(); ++i) {
        if (!(x[i] > 0.0) || !(y[i] > 0.0) || !std::isfinite(x[i]) || !std::isfinite(y[i]))
            return makeError(ErrorCode::InvalidInput, "fitPowerLaw: point " + std::to_string(i) + " is not positive and finite");
        lx.push_back(std::log(x[i]));
        ly.push_back(std::log(y[i]));
    }
    const double n = double(lx.size());
    double mx = 0, my = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) mx += lx[i], my += ly[i];
    mx /= n, my /= n;
    double sxx = 0, sxy = 0, syy = 0;
    for (std::size_t i = 0; i < lx.size(); ++i) {
        sxx += (lx[i] - mx) * (lx[i] - mx);
        sxy += (lx[i] - mx) * (ly[i] - my);
        syy += (ly[i] - my) * (ly[i] - my);
    }
    if (!(sxx > 0.0)) return makeError(ErrorCode::InvalidInput, "fitPowerLaw: all x are equal");
    PowerLawFit f;
    f.exponent = sxy / sxx;
    f.coefficient = std::exp(my - f.exponent * mx);
    // r^2 = 1 - SSres/SStot; a flat series (syy = 0) is fitted exactly by b = 0.
    f.r2 = syy > 0.0 ? (sxy * sxy) / (sxx * syy) : 1.0;
    return f;
}

} // namespace citylod::bench
