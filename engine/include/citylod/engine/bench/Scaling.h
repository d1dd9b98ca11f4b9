#pragma once
// Scaling exponent of a measured series (`citylod bench-build`): the least-squares fit of
// log(y) = log(a) + b log(x), so y ~ a x^b; b = 1 is linear, b = 2 quadratic. GL-free.

#include "citylod/core/Result.h"

#include <span>

namespace citylod::bench {

struct PowerLawFit {
    double exponent = 0.0;     // b
    double coefficient = 0.0;  // a
    double r2 = 0.0;           // coefficient of determination of the log-log fit (1 when exact)
};

// x and y of the same size, at least two points, every value > 0 and at least two distinct x. Errors
// (InvalidInput) say which condition failed.
Result<PowerLawFit> fitPowerLaw(std::span<const double> x, std::span<const double> y);

} // namespace citylod::bench
