#version 450 core
// One triangle covering the screen at the far plane (depth 1); drawn last with GL_LEQUAL, no depth writes.
// The far-plane point under each corner is formed here: it is linear in NDC, so the rasterizer's
// interpolation gives every pixel its own point and the fragment shader needs no matrix product (llvmpipe
// shades the sky wherever no building is; the image is the same to the last bit).
uniform mat4 uInverseViewProjection;  // of the rotation-only view
out vec4 vFar;
void main() {
    vec2 p = vec2((gl_VertexID << 1) & 2, gl_VertexID & 2) * 2.0 - 1.0;
    vFar = uInverseViewProjection * vec4(p, 1.0, 1.0);
    gl_Position = vec4(p, 1.0, 1.0);
}
