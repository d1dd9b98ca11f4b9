#version 450 core
// Camera-relative: uModelView already holds (origin - eye) in float, so large world coordinates never
// reach the GPU. Positions and normals are in the world frame (z up) apart from that translation.
layout(location = 0) in vec3 aPosition;
layout(location = 1) in vec3 aNormal;
layout(location = 2) in vec2 aUv;
layout(location = 3) in float aSemantic;  // SemanticClass of the surface (unused here; caps read it)
layout(location = 4) in float aCapable;   // 1 when the vertex's feature is closed (caps may count it)

uniform mat4 uModelView;
uniform mat4 uProjection;
// Section planes in the view frame (n·p + d >= 0 is kept); only the enabled GL_CLIP_DISTANCEi are used.
uniform vec4 uClipPlanes[6];
uniform int uClipCount;

out float gl_ClipDistance[6];

out vec3 vNormal;     // world frame
out vec2 vUv;
out vec3 vViewPos;    // view frame, for fog

void main() {
    vec4 viewPos = uModelView * vec4(aPosition, 1.0);
    vViewPos = viewPos.xyz;
    vNormal = aNormal;
    vUv = aUv;
    gl_Position = uProjection * viewPos;
    for (int i = 0; i < 6; ++i) gl_ClipDistance[i] = i < uClipCount ? dot(uClipPlanes[i], vec4(viewPos.xyz, 1.0)) : 1.0;
}
