#version 450 core
// Camera-relative: uModelView already holds (origin - eye) in float, so large world coordinates never
// reach the GPU. Positions and normals are in the world frame (z up) apart from that translation.
// Variants (Renderer picks one per frame): CITYLOD_SECTION_PLANES writes the clip distances, CITYLOD_FOG
// passes the view position the fog needs. Without them the vertex stage writes 9 fewer floats per vertex,
// which a software rasterizer pays for on every vertex it shades (docs/benchmarks.md, session 9).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in float aSemantic;  // SemanticClass of the surface (unused here; caps read it)
layout(location = 4) in float aCapable;   // 1 when the vertex's feature is closed (caps may count it)
// -1: sample the texture. Else the sRGB colour r·65536 + g·256 + b that a point-UV triangle would sample
// (TextureLevels.h): drawn as a colour, so texture levels it would have read may be left out.
layout(location = 5) in float aFlatColor;

uniform mat4 uModelView;
uniform mat4 uProjection;
// Section planes in the view frame (n·p + d >= 0 is kept); only the enabled GL_CLIP_DISTANCEi are used.
#ifdef CITYLOD_SECTION_PLANES
uniform vec4 uClipPlanes[6];
uniform int uClipCount;
out float gl_ClipDistance[6];
#endif

out vec3 vNormal;     // world frame
out vec2 vUv;
#ifdef CITYLOD_FOG
out vec3 vViewPos;    // view frame, for fog
#endif
flat out vec4 vFlatColor;  // linear rgb, a = 1 when it replaces the texture (every vertex of its triangle agrees)

vec3 srgbToLinear(vec3 c) {
    return mix(c / 12.92, pow((c + 0.055) / 1.055, vec3(2.4)), greaterThan(c, vec3(0.04045)));
}

void main() {
    vec4 viewPos = uModelView * vec4(aPosition, 1.0);
#ifdef CITYLOD_FOG
    vViewPos = viewPos.xyz;
#endif
    vNormal = aNormal;
    vUv = aUv;
    if (aFlatColor >= 0.0) {
        uint c = uint(aFlatColor);
        vFlatColor = vec4(srgbToLinear(vec3((c >> 16) & 255u, (c >> 8) & 255u, c & 255u) / 255.0), 1.0);
    } else {
        vFlatColor = vec4(0.0);
    }
    gl_Position = uProjection * viewPos;
#ifdef CITYLOD_SECTION_PLANES
    for (int i = 0; i < 6; ++i) gl_ClipDistance[i] = i < uClipCount ? dot(uClipPlanes[i], vec4(viewPos.xyz, 1.0)) : 1.0;
#endif
}
