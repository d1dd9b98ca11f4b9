#version 450 core
// Camera-relative: uModelView already holds (origin - eye) in float, so large world coordinates never
// reach the GPU. Positions and normals are in the world frame (z up) apart from that translation.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;

uniform mat4 uModelView;
uniform mat4 uProjection;

out vec3 vNormal;     // world frame
out vec2 vUv;
out vec3 vViewPos;    // view frame, for fog

void main() {
    vec4 viewPos = uModelView * vec4(aPosition, 1.0);
    vViewPos = viewPos.xyz;
    vNormal = aNormal;
    vUv = aUv;
    gl_Position = uProjection * viewPos;
}
