#version 450 core
// Camera-relative: uModelView already holds (origin - eye) in float, so large world coordinates never
// reach the GPU. Positions and normals are in the world frame (z up) apart from that translation.
// Variants (Renderer picks one per frame): CITYLOD_SECTION_PLANES writes the clip distances, CITYLOD_FOG
// passes the view position the fog needs. Without them the vertex stage writes 9 fewer floats per vertex,
// which a software rasterizer pays for on every vertex it shades (docs/benchmarks.md, session 9).
// Lighting: the plain variant lights each vertex here and hands the fragment stage the light already in the
// display encoding (linear^(1/2.2), GpuModelImpl.h kDisplayGamma), with the base colour folded in; the
// fragment multiplies it by the display-encoded texel or, where no texel is fetched, takes it as it is
// (vColor below). Our surfaces are flat-faced, so a vertex's light is its face's light and the image is the
// per-pixel one (curved surfaces get Gouraud shading).
// The fog variant (also drawn for debug tints and double-sided surfaces, Renderer.cpp) passes the normal
// and lights each fragment in linear light as before.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in float aSemantic;  // SemanticClass of the surface (unused here; caps read it)
layout(location = 4) in float aCapable;   // 1 when the vertex's feature is closed (caps may count it)
// -1: sample the texture. Else the colour r·65536 + g·256 + b that a point-UV triangle would sample
// (TextureLevels.h), display-encoded like the textures: drawn as a colour, so texture levels it would have
// read may be left out.
layout(location = 5) in float aFlatColor;

uniform mat4 uModelView;
uniform mat4 uProjection;
#ifndef CITYLOD_FOG
uniform vec4 uBaseColor;
uniform vec3 uSunDirection;
uniform vec3 uFillDirection;
#endif
// Section planes in the view frame (n·p + d >= 0 is kept); only the enabled GL_CLIP_DISTANCEi are used.
#ifdef CITYLOD_SECTION_PLANES
uniform vec4 uClipPlanes[6];
uniform int uClipCount;
out float gl_ClipDistance[6];
#endif

out vec2 vUv;
#ifdef CITYLOD_FOG
out vec3 vNormal;     // world frame
out vec3 vViewPos;    // view frame, for fog
// a = 1 when it replaces the texture (every vertex of its triangle agrees); rgb linear
flat out vec4 vFlatColor;
#else
// The display-encoded light with the base colour folded in, times the flat colour where a point-UV
// triangle has one (a = 1: the fragment is rgb as it is) or where the primitive has no texture (a = 1);
// a = 0: the fragment is the texel times rgb. Interpolated, not flat: every vertex of a point-UV triangle
// carries the same colour and flag (Renderer::prepare duplicates shared vertices), so the interpolated
// product is the colour times the interpolated light, and curved surfaces keep their Gouraud light.
// One input instead of a light and a flat colour: llvmpipe sets up and stores interpolation
// coefficients per input for every triangle.
out vec4 vColor;
uniform bool uHasTexture;
#endif

void main() {
    vec4 viewPos = uModelView * vec4(aPosition, 1.0);
#ifdef CITYLOD_FOG
    vViewPos = viewPos.xyz;
#endif
    vUv = aUv;
    vec3 encoded = vec3(0.0);
    if (aFlatColor >= 0.0) {
        uint c = uint(aFlatColor);
        encoded = vec3((c >> 16) & 255u, (c >> 8) & 255u, c & 255u) / 255.0;
    }
#ifdef CITYLOD_FOG
    vFlatColor = aFlatColor >= 0.0 ? vec4(pow(encoded, vec3(2.2)), 1.0) : vec4(0.0);
    vNormal = aNormal;
#else
    // The same light mesh.frag's fog variant computes per fragment (keep the two in step).
    vec3 n = normalize(aNormal);
    float sun = max(dot(n, uSunDirection), 0.0);
    vec3 ambient = mix(vec3(0.30, 0.29, 0.27), vec3(0.42, 0.45, 0.50), 0.5 + 0.5 * n.z);
    float fill = max(dot(n, uFillDirection), 0.0) * 0.12;
    vec3 light = pow(uBaseColor.rgb * (ambient + fill + vec3(1.0, 0.97, 0.92) * sun * 0.75), vec3(1.0 / 2.2));
    if (!uHasTexture) vColor = vec4(light, 1.0);
    else if (aFlatColor >= 0.0) vColor = vec4(encoded * light, 1.0);
    else vColor = vec4(light, 0.0);
#endif
    gl_Position = uProjection * viewPos;
#ifdef CITYLOD_SECTION_PLANES
    for (int i = 0; i < 6; ++i) gl_ClipDistance[i] = i < uClipCount ? dot(uClipPlanes[i], vec4(viewPos.xyz, 1.0)) : 1.0;
#endif
}
