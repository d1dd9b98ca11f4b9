#version 450 core
// A section cap: one quad on the plane, corners relative to the eye (formed in double on the CPU), with
// plane-space coordinates for the hatch. The other section planes clip it (view frame).
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec2 aPlaneUv;

uniform mat4 uRotationView;
uniform mat4 uProjection;
uniform vec4 uClipPlanes[6];
uniform int uClipCount;

out vec2 vPlaneUv;
out float gl_ClipDistance[6];

void main() {
    vec4 viewPos = uRotationView * vec4(aPosition, 1.0);
    vPlaneUv = aPlaneUv;
    gl_Position = uProjection * viewPos;
    for (int i = 0; i < 6; ++i) gl_ClipDistance[i] = i < uClipCount ? dot(uClipPlanes[i], vec4(viewPos.xyz, 1.0)) : 1.0;
}
