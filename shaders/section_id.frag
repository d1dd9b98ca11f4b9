#version 450 core
// Writes the cap class of the nearest surface behind the plane (depth-tested), chosen by facing: a back
// face means "inside this surface's volume", a front face "inside the enclosing one" (Section.h,
// capClass). Fragments of open features are discarded, so they neither count in the stencil nor colour.
flat in int vSemantic;
flat in float vCapable;

uniform int uCapClassBack[16];
uniform int uCapClassFront[16];
// 0: every closed feature (id pass); 1: outward-facing ones only, 2: inward-facing ones only (the two
// stencil passes, whose front/back operations are swapped for the second).
uniform int uOrientationPass;

out vec4 fragId;

void main() {
    if (vCapable < 0.5) discard;  // open feature
    bool inward = vCapable > 1.5;  // a closed feature whose faces point into it
    if ((uOrientationPass == 1 && inward) || (uOrientationPass == 2 && !inward)) discard;
    bool front = gl_FrontFacing != inward;  // facing relative to the feature's outside
    int s = clamp(vSemantic, 0, 15);
    int c = front ? uCapClassFront[s] : uCapClassBack[s];
    fragId = vec4(float(c + 1) / 255.0, 0.0, 0.0, 1.0);  // 0 stays "no surface"
    // Adjacent volumes share faces (a room's side and the wall element next to it). At equal depth the
    // back face must win: the plane point is inside the room that face bounds. Front faces are pushed
    // back by a few steps of the 24-bit depth buffer (a constant in window depth, so it never reaches
    // past a real surface behind).
    gl_FragDepth = front ? min(gl_FragCoord.z + 8.0 / 16777216.0, 1.0) : gl_FragCoord.z;
}
