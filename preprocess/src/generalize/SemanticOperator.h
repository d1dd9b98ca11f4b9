#pragma once
// The "semantic" HLOD operator (internal; reached through makeNamedOperator).

#include "citylod/preprocess/Generalize.h"

namespace citylod::generalize {

// semanticGeneralize of the children's union with E(t), t in metres; the taxonomy is copied.
Operator semanticOperator(double t, const Taxonomy& taxonomy, const HlodOptions& options);

} // namespace citylod::generalize
