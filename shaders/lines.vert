#version 450 core
// Debug lines (bounding volumes): positions are already relative to the eye (formed in double on the CPU),
// so uViewProjection holds the camera rotation and projection only.
layout(location = 0) in vec3 aPosition;

uniform mat4 uViewProjection;
// Section planes in the eye-relative world frame (n·p + d >= 0 is kept).
uniform vec4 uClipPlanes[6];
uniform int uClipCount;

out float gl_ClipDistance[6];

void main() {
    gl_Position = uViewProjection * vec4(aPosition, 1.0);
    for (int i = 0; i < 6; ++i) gl_ClipDistance[i] = i < uClipCount ? dot(uClipPlanes[i], vec4(aPosition, 1.0)) : 1.0;
}
