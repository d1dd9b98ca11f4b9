#version 450 core
// Vertical gradient from horizon to zenith by the elevation of the view ray through each pixel.
in vec2 vNdc;
uniform mat4 uInverseViewProjection;  // of the rotation-only view
uniform vec3 uHorizonColor;
uniform vec3 uZenithColor;
out vec4 fragColor;
void main() {
    vec4 far = uInverseViewProjection * vec4(vNdc, 1.0, 1.0);
    vec3 dir = normalize(far.xyz / far.w);
    float t = clamp(dir.z, 0.0, 1.0);
    vec3 ground = uHorizonColor * 0.8;
    vec3 color = dir.z >= 0.0 ? mix(uHorizonColor, uZenithColor, pow(t, 0.6)) : ground;
    fragColor = vec4(pow(color, vec3(1.0 / 2.2)), 1.0);
}
