# Script mode helper for EmbedShaders.cmake: IN, OUT, NAME, IDENT.
file(READ "${IN}" text)
# A raw string delimiter that cannot appear in GLSL.
set(content "// Generated from ${IN}; do not edit.\n#include \"citylod/engine/EmbeddedShaders.h\"\nnamespace citylod::shaders {\nextern const EmbeddedShader k_${IDENT};\nconst EmbeddedShader k_${IDENT}{\"${NAME}\", \"${IN}\", R\"citylod_glsl(${text})citylod_glsl\"};\n}\n")
file(WRITE "${OUT}.tmp" "${content}")
file(RENAME "${OUT}.tmp" "${OUT}")
