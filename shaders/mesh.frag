#version 450 core
// Lambert sun + hemisphere ambient, texture times base colour, exponential-squared distance fog.
// Output is display-encoded, linear^(1/2.2); textures are stored in that encoding (GpuModelImpl.h).
// Plain variant: the vertex stage lit the surface (vColor: base colour folded in, encoded; times the flat
// colour of point-UV triangles and untextured primitives, a = 1), so a fragment is vColor or the texel
// times it: (albedo * light)^(1/2.2) = albedo^(1/2.2) * light^(1/2.2), no decode, no pow.
// CITYLOD_FOG: the variant with fog, and the one Renderer draws debug tints and double-sided surfaces
// with (uFogDensity 0 leaves the fog term out exactly): decodes the texel and lights each fragment in linear
// light, then encodes at the end.
// CITYLOD_SCREEN_DOOR: the cross-fade variant (CrossFade.h): a draw keeps only the pixels whose 4x4
// Bayer threshold lies on its side of uScreenDoor. A separate variant because a shader that can discard
// loses early depth testing on llvmpipe, which every opaque draw would then pay for.
in vec2 vUv;
#ifdef CITYLOD_FOG
in vec3 vNormal;
in vec3 vViewPos;
flat in vec4 vFlatColor;
#else
in vec4 vColor;  // mesh.vert: the light (times the flat colour when a = 1)
#endif

uniform vec4 uBaseColor;
uniform vec4 uTint;  // debug colour (rgb, linear) replacing uTint.a of the albedo; a = 0 leaves it
uniform bool uHasTexture;
uniform sampler2D uTexture;
uniform vec3 uSunDirection;
uniform vec3 uFillDirection;  // normalize(-sunDirection.xy, 0): the side opposite the sun, set once a frame
uniform vec3 uHorizonColor;
uniform vec3 uZenithColor;
uniform float uFogDensity;
#ifdef CITYLOD_SCREEN_DOOR
uniform vec2 uScreenDoor;  // x: coverage c; y = 0 keeps thresholds b < c (fading in), 1 keeps b >= 1 - c
#endif

out vec4 fragColor;

void main() {
#ifdef CITYLOD_SCREEN_DOOR
    // Ordered-dither thresholds (b + 0.5) / 16 of the 4x4 Bayer matrix: every 16 pixels hold each once.
    const float bayer[16] = float[16](0.0, 8.0, 2.0, 10.0, 12.0, 4.0, 14.0, 6.0, 3.0, 11.0, 1.0, 9.0, 15.0, 7.0, 13.0, 5.0);
    ivec2 p = ivec2(gl_FragCoord.xy) & 3;
    float b = (bayer[p.y * 4 + p.x] + 0.5) / 16.0;
    if (uScreenDoor.y > 0.5 ? b < 1.0 - uScreenDoor.x : b >= uScreenDoor.x) discard;
#endif
#ifndef CITYLOD_FOG
    fragColor = vec4(vColor.a > 0.5 ? vColor.rgb : texture(uTexture, vUv).rgb * vColor.rgb, 1.0);
#else
    vec3 n = normalize(vNormal);
    if (!gl_FrontFacing) n = -n;
    vec4 albedo = uBaseColor;
    if (uHasTexture) albedo.rgb *= vFlatColor.a > 0.5 ? vFlatColor.rgb : pow(texture(uTexture, vUv).rgb, vec3(2.2));
    albedo.rgb = mix(albedo.rgb, uTint.rgb, uTint.a);
    float sun = max(dot(n, uSunDirection), 0.0);
    // Sky light from above, bounce light from the ground, both nearly neutral so surface colours read
    // true; a weak fill from the side opposite the sun keeps shadowed facades legible.
    vec3 ambient = mix(vec3(0.30, 0.29, 0.27), vec3(0.42, 0.45, 0.50), 0.5 + 0.5 * n.z);
    float fill = max(dot(n, uFillDirection), 0.0) * 0.12;
    vec3 color = albedo.rgb * (ambient + fill + vec3(1.0, 0.97, 0.92) * sun * 0.75);
#ifdef CITYLOD_FOG
    float d = length(vViewPos) * uFogDensity;
    float fog = 1.0 - exp(-d * d);
    color = mix(color, uHorizonColor, clamp(fog, 0.0, 1.0));
#endif
    fragColor = vec4(pow(color, vec3(1.0 / 2.2)), 1.0);
#endif
}
