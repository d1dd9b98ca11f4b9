#pragma once
// The "cellblock" HLOD operator (internal; reached through makeNamedOperator).

#include "citylod/preprocess/Generalize.h"

namespace citylod::generalize {

Operator cellBlockOperator(const GeneralizeContext& context, const HlodOptions& options);

} // namespace citylod::generalize
