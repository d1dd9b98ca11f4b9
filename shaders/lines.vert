#version 450 core
// Debug lines (bounding volumes): positions are already relative to the eye (formed in double on the CPU),
// so uViewProjection holds the camera rotation and projection only.
layout(location = 0) in vec3 aPosition;

uniform mat4 uViewProjection;

void main() {
    gl_Position = uViewProjection * vec4(aPosition, 1.0);
}
