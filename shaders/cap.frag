#version 450 core
// Cap colour: the class written by the id pass under this pixel, a fixed palette, and diagonal hatch
// lines in plane space (metres on the plane, so they stay put when the camera moves). Drawn only where
// the stencil count of this plane is non-zero; depth is the plane's, so caps occlude and are occluded.
in vec2 vPlaneUv;

uniform sampler2D uIdTexture;
uniform vec3 uCapColors[16];
uniform bool uHatching;
uniform float uHatchSpacing;

out vec4 fragColor;

void main() {
    int c = int(texelFetch(uIdTexture, ivec2(gl_FragCoord.xy), 0).r * 255.0 + 0.5) - 1;
    vec3 color = uCapColors[clamp(c, 0, 15)];
    if (uHatching) {
        // Distance to the nearest hatch line in periods, filtered over the pixel footprint so distant
        // caps fade to a uniform tone instead of aliasing into moire.
        float x = (vPlaneUv.x + vPlaneUv.y) / uHatchSpacing;
        float w = max(fwidth(x), 1e-4);
        float d = abs(fract(x) - 0.5);  // 0.5 on a line centre, 0 half way between lines
        float line = w < 0.4 ? smoothstep(0.4 - w, 0.4 + w, d) : 0.2;
        color *= mix(1.0, 0.45, line);
    }
    fragColor = vec4(pow(color, vec3(1.0 / 2.2)), 1.0);
}
