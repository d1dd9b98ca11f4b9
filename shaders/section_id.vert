#version 450 core
// Section passes over the meshes that cross one plane: the stencil count and the cap-class id. Same
// camera-relative transform as mesh.vert; only this pass's plane clips (uClipPlanes[0], view frame).
layout(location = 0) in vec3 aPosition;
layout(location = 3) in float aSemantic;
layout(location = 4) in float aCapable;

uniform mat4 uModelView;
uniform mat4 uProjection;
uniform vec4 uClipPlanes[6];
uniform int uClipCount;

flat out int vSemantic;
flat out float vCapable;
out float gl_ClipDistance[6];

void main() {
    vec4 viewPos = uModelView * vec4(aPosition, 1.0);
    vSemantic = int(aSemantic + 0.5);
    vCapable = aCapable;
    gl_Position = uProjection * viewPos;
    for (int i = 0; i < 6; ++i) gl_ClipDistance[i] = i < uClipCount ? dot(uClipPlanes[i], vec4(viewPos.xyz, 1.0)) : 1.0;
}
