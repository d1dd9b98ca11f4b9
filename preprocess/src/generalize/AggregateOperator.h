#pragma once
// The "aggregate" HLOD operator (internal; reached through makeNamedOperator).

#include "citylod/preprocess/Generalize.h"

namespace citylod::generalize {

// `pixels`: the closing distance in pixels at the node's largest display size (> 0).
Operator aggregateOperator(const GeneralizeContext& context, const HlodOptions& options, double pixels);

} // namespace citylod::generalize
