#version 450 core
// Vertical gradient from horizon to zenith by the elevation of the view ray through each pixel.
in vec4 vFar;  // homogeneous far-plane point of the pixel in the rotation-only view frame (sky.vert)
uniform vec3 uHorizonColor;
uniform vec3 uZenithColor;
out vec4 fragColor;
void main() {
    vec3 dir = normalize(vFar.xyz / vFar.w);
    float t = clamp(dir.z, 0.0, 1.0);
    vec3 ground = uHorizonColor * 0.8;
    vec3 color = dir.z >= 0.0 ? mix(uHorizonColor, uZenithColor, pow(t, 0.6)) : ground;
    fragColor = vec4(pow(color, vec3(1.0 / 2.2)), 1.0);
}
