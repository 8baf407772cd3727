// A surface cache's box filter: texel (i, j) the mean of the fine grid's texels i − 1 … i,
// j − 1 … j (a pixel's side, centred at (i·τ, j·τ)), as one bilinear fetch at the corner
// they share.
uniform sampler2D u_fine;
out vec4 o_mean;
void main() {
  vec2 texel = 1.0 / vec2(textureSize(u_fine, 0));
  vec2 c = gl_FragCoord.xy - 0.5;
  o_mean = texture(u_fine, c * texel);
}
