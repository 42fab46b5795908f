// SplatView: the viewer page's client-side renderer of decoded Gaussians (GAUSSIANS_Q frames,
// web/gaussians_q.js) in WebGL2, drawing what the server's CPU renderer draws
// (core/render/render_reference.cc, splatting.md §1) within blending rounding:
//
//   per Gaussian (vertex shader): p_view = R·p + t, near cull z ≤ 0.2; Σ = R_q S Sᵀ R_qᵀ; the EWA
//     2D covariance T Σ Tᵀ (T = J·W, x/z and y/z clamped to ±1.3·tan(fov/2) inside J) + 0.3 on the
//     diagonal; its conic; colour from SH degree 1 seen along normalize(p − campos),
//     max(c + 0.5, 0); a screen quad along Σ2D's axes over the ellipse where o·e^power can
//     reach 1/255;
//   per pixel (fragment shader): power = −½(A dx² + C dy²) − B dx dy, α = min(0.99, o·e^power),
//     skipped below 1/255;
//   order: sorted on the CPU by view depth (a 16-bit counting sort), drawn back to front with the
//     "over" operator (ONE, ONE_MINUS_SRC_ALPHA) onto the background, which gives the front-to-back
//     sum Σ c·α·T + T·background of the CPU renderer (without its 1e-4 transmittance stop). The
//     blending runs in a float framebuffer (RGBA32F with EXT_float_blend, else RGBA16F), copied to
//     the canvas once at the end, so 8-bit rounding happens once, as in the server's PNG.
//
// Cameras are the server's pinhole: { width, height, fx, fy, cx, cy, worldToCamera: 16 numbers,
// row-major, OpenCV axes (x right, y down, z forward) }.
//
//   const view = new SplatView(canvas);       // throws when WebGL2 or float rendering is missing
//   view.setGaussians(decoded);               // GaussiansQ.decodeFrame's result
//   const { sortMs, drawMs } = view.draw(camera, [1, 1, 1]);
'use strict';

(function () {
  const kTexelsPerGaussian = 6;  // (p, o), q, (s, 0), sh[0..3], sh[4..7], sh[8..11]
  const kDataWidth = 4096;       // texels per row of the data texture
  const kDepthBins = 65536;

  const kVertexShader = `#version 300 es
precision highp float;
precision highp int;
uniform highp sampler2D u_data;
uniform highp usampler2D u_order;  // back-to-front Gaussian indices
uniform mat3 u_rotation;      // world → camera
uniform vec3 u_translation;
uniform vec4 u_intrinsics;    // fx, fy, cx, cy
uniform vec2 u_size;          // width, height in pixels
uniform vec2 u_tan_fov;       // tan(fov_x / 2), tan(fov_y / 2)
uniform vec3 u_campos;
out vec3 v_rgb;
out vec3 v_conic;
out float v_opacity;
out vec2 v_centre;

const float kC0 = 0.28209479177387814, kC1 = 0.4886025119029199;

vec4 Fetch(uint i) {
  return texelFetch(u_data, ivec2(int(i % ${kDataWidth}u), int(i / ${kDataWidth}u)), 0);
}

void Cull() { gl_Position = vec4(0.0, 0.0, 2.0, 1.0); }  // outside the clip volume

// Six vertices (two triangles) per Gaussian, not instancing: software WebGL (SwiftShader, as in
// headless browsers) runs instanced draws an order of magnitude slower.
const int kCorners[6] = int[6](0, 1, 2, 1, 3, 2);

void main() {
  uint k = uint(gl_VertexID) / 6u;
  uint index = texelFetch(u_order, ivec2(int(k % ${kDataWidth}u), int(k / ${kDataWidth}u)), 0).r;
  uint base = index * ${kTexelsPerGaussian}u;
  vec4 po = Fetch(base), q = Fetch(base + 1u);
  vec3 s = Fetch(base + 2u).xyz;
  vec4 h0 = Fetch(base + 3u), h1 = Fetch(base + 4u), h2 = Fetch(base + 5u);
  vec3 pv = u_rotation * po.xyz + u_translation;
  float opacity = po.w;
  if (pv.z <= 0.2 || opacity < 1.0 / 255.0) { Cull(); return; }

  float w = q.x, x = q.y, y = q.z, z = q.w;  // (w, x, y, z)
  mat3 rq = transpose(mat3(  // rows as written, transposed into GLSL's columns
      1.0 - 2.0 * (y * y + z * z), 2.0 * (x * y - w * z), 2.0 * (x * z + w * y),
      2.0 * (x * y + w * z), 1.0 - 2.0 * (x * x + z * z), 2.0 * (y * z - w * x),
      2.0 * (x * z - w * y), 2.0 * (y * z + w * x), 1.0 - 2.0 * (x * x + y * y)));
  mat3 m = rq * mat3(s.x, 0.0, 0.0, 0.0, s.y, 0.0, 0.0, 0.0, s.z);
  mat3 sigma = m * transpose(m);

  float fx = u_intrinsics.x, fy = u_intrinsics.y;
  vec2 lim = 1.3 * u_tan_fov;
  float tz = pv.z;
  float txc = clamp(pv.x / tz, -lim.x, lim.x) * tz, tyc = clamp(pv.y / tz, -lim.y, lim.y) * tz;
  // J (2×3) as the first two columns of a mat3x2 transposed: rows j0, j1.
  vec3 j0 = vec3(fx / tz, 0.0, -(fx * txc) / (tz * tz));
  vec3 j1 = vec3(0.0, fy / tz, -(fy * tyc) / (tz * tz));
  vec3 t0 = j0 * u_rotation, t1 = j1 * u_rotation;  // rows of T = J·W
  float a = dot(t0, sigma * t0) + 0.3, b = dot(t0, sigma * t1), c = dot(t1, sigma * t1) + 0.3;
  float det = a * c - b * b;
  if (!(det > 0.0)) { Cull(); return; }
  v_conic = vec3(c / det, -b / det, a / det);
  float mid = 0.5 * (a + c);
  float lambda1 = mid + sqrt(max(0.1, mid * mid - det));
  float lambda2 = max(mid - sqrt(max(0.0, mid * mid - det)), 0.0);
  // The quad: the ellipse where o·e^power reaches 1/255 (power = −d²/2, d the Mahalanobis
  // distance), whose axes are Σ2D's eigenvectors — every pixel the CPU renderer blends (its tiles
  // cover that ellipse but for slivers of α ≈ 1/255), and far fewer fragments than a square.
  float reach = 2.0 * log(255.0 * opacity);
  vec2 major = abs(b) > 1e-9 ? normalize(vec2(b, lambda1 - a)) : (a >= c ? vec2(1.0, 0.0) : vec2(0.0, 1.0));
  vec2 minor = vec2(-major.y, major.x);
  vec2 centre = vec2(fx * pv.x / tz + u_intrinsics.z, fy * pv.y / tz + u_intrinsics.w);

  vec3 d = normalize(po.xyz - u_campos);
  vec3 sh0 = h0.xyz, sh1 = vec3(h0.w, h1.xy), sh2 = vec3(h1.zw, h2.x), sh3 = h2.yzw;
  v_rgb = max(kC0 * sh0 - kC1 * d.y * sh1 + kC1 * d.z * sh2 - kC1 * d.x * sh3 + 0.5, 0.0);
  v_opacity = opacity;
  v_centre = centre;
  int id = kCorners[gl_VertexID % 6];
  vec2 corner = vec2(float(id & 1), float(id >> 1)) * 2.0 - 1.0;
  vec2 pixel = centre + corner.x * sqrt(reach * lambda1) * major + corner.y * sqrt(reach * lambda2) * minor;
  gl_Position = vec4(pixel.x / u_size.x * 2.0 - 1.0, 1.0 - pixel.y / u_size.y * 2.0, 0.0, 1.0);
}`;

  const kFragmentShader = `#version 300 es
precision highp float;
uniform vec2 u_size;
in vec3 v_rgb;
in vec3 v_conic;
in float v_opacity;
in vec2 v_centre;
out vec4 colour;
void main() {
  vec2 d = v_centre - vec2(gl_FragCoord.x, u_size.y - gl_FragCoord.y);
  float power = -0.5 * (v_conic.x * d.x * d.x + v_conic.z * d.y * d.y) - v_conic.y * d.x * d.y;
  if (power > 0.0) discard;
  float alpha = min(0.99, v_opacity * exp(power));
  if (alpha < 1.0 / 255.0) discard;
  colour = vec4(v_rgb * alpha, alpha);
}`;

  // The float framebuffer onto the canvas (one triangle over the viewport).
  const kCopyVertexShader = `#version 300 es
void main() { gl_Position = vec4(float((gl_VertexID & 1) * 4 - 1), float((gl_VertexID >> 1) * 4 - 1), 0.0, 1.0); }`;
  const kCopyFragmentShader = `#version 300 es
precision highp float;
uniform highp sampler2D u_image;
out vec4 colour;
void main() { colour = vec4(clamp(texelFetch(u_image, ivec2(gl_FragCoord.xy), 0).rgb, 0.0, 1.0), 1.0); }`;

  function Compile(gl, vertex, fragment) {
    const program = gl.createProgram();
    for (const [type, source] of [[gl.VERTEX_SHADER, vertex], [gl.FRAGMENT_SHADER, fragment]]) {
      const shader = gl.createShader(type);
      gl.shaderSource(shader, source);
      gl.compileShader(shader);
      if (!gl.getShaderParameter(shader, gl.COMPILE_STATUS)) throw new Error(`SplatView: shader: ${gl.getShaderInfoLog(shader)}`);
      gl.attachShader(program, shader);
    }
    gl.linkProgram(program);
    if (!gl.getProgramParameter(program, gl.LINK_STATUS)) throw new Error(`SplatView: program: ${gl.getProgramInfoLog(program)}`);
    return program;
  }

  class SplatView {
    constructor(canvas) {
      const gl = canvas.getContext('webgl2', { alpha: false, antialias: false, depth: false, preserveDrawingBuffer: true });
      if (!gl) throw new Error('WebGL2 is not available in this browser');
      if (!gl.getExtension('EXT_color_buffer_float')) throw new Error('WebGL2 without EXT_color_buffer_float (float render targets)');
      this.float32 = !!gl.getExtension('EXT_float_blend');  // blending into RGBA32F
      this.gl = gl;
      this.canvas = canvas;
      this.splat = Compile(gl, kVertexShader, kFragmentShader);
      this.copy = Compile(gl, kCopyVertexShader, kCopyFragmentShader);
      this.uniforms = {};
      for (const name of ['u_data', 'u_order', 'u_rotation', 'u_translation', 'u_intrinsics', 'u_size', 'u_tan_fov', 'u_campos']) {
        this.uniforms[name] = gl.getUniformLocation(this.splat, name);
      }
      this.dataTexture = gl.createTexture();
      this.orderTexture = gl.createTexture();
      this.count = 0;
      this.positions = null;
      this.order = new Uint32Array(0);
      this.depthKeys = new Uint16Array(0);
      this.depths = new Float32Array(0);
      this.bins = new Uint32Array(kDepthBins);
      this.target = null;  // { texture, framebuffer, width, height }
    }

    // Uploads the frame's Gaussians: one RGBA32F texel row set of kTexelsPerGaussian per Gaussian.
    setGaussians(g) {
      const n = g.count, gl = this.gl;
      const rows = Math.max(1, Math.ceil((n * kTexelsPerGaussian) / kDataWidth));
      const orderRows = Math.max(1, Math.ceil(n / kDataWidth));
      if (!this.packed || this.packed.length !== rows * kDataWidth * 4) this.packed = new Float32Array(rows * kDataWidth * 4);
      const out = this.packed, p = g.positions, q = g.rotations, s = g.scales, o = g.opacities, sh = g.sh;
      for (let i = 0; i < n; ++i) {
        const b = i * 24;
        out[b] = p[3 * i]; out[b + 1] = p[3 * i + 1]; out[b + 2] = p[3 * i + 2]; out[b + 3] = o[i];
        out[b + 4] = q[4 * i]; out[b + 5] = q[4 * i + 1]; out[b + 6] = q[4 * i + 2]; out[b + 7] = q[4 * i + 3];
        out[b + 8] = s[3 * i]; out[b + 9] = s[3 * i + 1]; out[b + 10] = s[3 * i + 2]; out[b + 11] = 0;
        for (let k = 0; k < 12; ++k) out[b + 12 + k] = sh[12 * i + k];
      }
      gl.bindTexture(gl.TEXTURE_2D, this.dataTexture);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.RGBA32F, kDataWidth, rows, 0, gl.RGBA, gl.FLOAT, out);
      if (this.order.length !== orderRows * kDataWidth) {
        this.order = new Uint32Array(orderRows * kDataWidth);
        this.depthKeys = new Uint16Array(n);
        this.depths = new Float32Array(n);
      }
      this.positions = p.slice(0, 3 * n);  // kept for sorting at other viewpoints
      this.count = n;
    }

    // Back to front by view depth z = r₂·p + t₂: a counting sort on 16-bit keys.
    sortByDepth(camera) {
      const n = this.count, m = camera.worldToCamera, p = this.positions, depths = this.depths, keys = this.depthKeys;
      let lo = Infinity, hi = -Infinity;
      for (let i = 0; i < n; ++i) {
        const z = m[8] * p[3 * i] + m[9] * p[3 * i + 1] + m[10] * p[3 * i + 2] + m[11];
        depths[i] = z;
        if (z < lo) lo = z;
        if (z > hi) hi = z;
      }
      const scale = hi > lo ? (kDepthBins - 1) / (hi - lo) : 0;
      const bins = this.bins;
      bins.fill(0);
      for (let i = 0; i < n; ++i) {
        const key = (kDepthBins - 1) - Math.floor((depths[i] - lo) * scale);  // far first
        keys[i] = key;
        bins[key]++;
      }
      for (let k = 0, sum = 0; k < kDepthBins; ++k) { const c = bins[k]; bins[k] = sum; sum += c; }
      for (let i = 0; i < n; ++i) this.order[bins[keys[i]]++] = i;
    }

    ensureTarget(width, height) {
      const gl = this.gl;
      if (this.target && this.target.width === width && this.target.height === height) return this.target;
      if (this.target) { gl.deleteTexture(this.target.texture); gl.deleteFramebuffer(this.target.framebuffer); }
      const texture = gl.createTexture();
      gl.bindTexture(gl.TEXTURE_2D, texture);
      gl.texStorage2D(gl.TEXTURE_2D, 1, this.float32 ? gl.RGBA32F : gl.RGBA16F, width, height);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);  // float textures: unfiltered
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      const framebuffer = gl.createFramebuffer();
      gl.bindFramebuffer(gl.FRAMEBUFFER, framebuffer);
      gl.framebufferTexture2D(gl.FRAMEBUFFER, gl.COLOR_ATTACHMENT0, gl.TEXTURE_2D, texture, 0);
      if (gl.checkFramebufferStatus(gl.FRAMEBUFFER) !== gl.FRAMEBUFFER_COMPLETE) throw new Error('SplatView: float framebuffer incomplete');
      this.target = { texture, framebuffer, width, height };
      return this.target;
    }

    draw(camera, background) {
      const gl = this.gl, { width, height } = camera;
      const t0 = performance.now();
      this.sortByDepth(camera);
      const t1 = performance.now();
      if (this.canvas.width !== width || this.canvas.height !== height) {
        this.canvas.width = width;
        this.canvas.height = height;
      }
      const target = this.ensureTarget(width, height);
      gl.bindFramebuffer(gl.FRAMEBUFFER, target.framebuffer);
      gl.viewport(0, 0, width, height);
      gl.clearColor(background[0], background[1], background[2], 1);
      gl.clear(gl.COLOR_BUFFER_BIT);
      gl.activeTexture(gl.TEXTURE1);
      gl.bindTexture(gl.TEXTURE_2D, this.orderTexture);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MIN_FILTER, gl.NEAREST);
      gl.texParameteri(gl.TEXTURE_2D, gl.TEXTURE_MAG_FILTER, gl.NEAREST);
      gl.texImage2D(gl.TEXTURE_2D, 0, gl.R32UI, kDataWidth, this.order.length / kDataWidth, 0, gl.RED_INTEGER,
                    gl.UNSIGNED_INT, this.order);
      gl.useProgram(this.splat);
      gl.uniform1i(this.uniforms.u_order, 1);
      const m = camera.worldToCamera, u = this.uniforms;
      // GLSL mat3 is column-major: pass Rᵀ's rows, i.e. R's columns.
      gl.uniformMatrix3fv(u.u_rotation, false, [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]]);
      gl.uniform3f(u.u_translation, m[3], m[7], m[11]);
      gl.uniform4f(u.u_intrinsics, camera.fx, camera.fy, camera.cx, camera.cy);
      gl.uniform2f(u.u_size, width, height);
      gl.uniform2f(u.u_tan_fov, 0.5 * width / camera.fx, 0.5 * height / camera.fy);
      // Camera centre −Rᵀt.
      gl.uniform3f(u.u_campos, -(m[0] * m[3] + m[4] * m[7] + m[8] * m[11]), -(m[1] * m[3] + m[5] * m[7] + m[9] * m[11]),
                   -(m[2] * m[3] + m[6] * m[7] + m[10] * m[11]));
      gl.activeTexture(gl.TEXTURE0);
      gl.bindTexture(gl.TEXTURE_2D, this.dataTexture);
      gl.uniform1i(u.u_data, 0);
      gl.enable(gl.BLEND);
      gl.blendFunc(gl.ONE, gl.ONE_MINUS_SRC_ALPHA);
      gl.drawArrays(gl.TRIANGLES, 0, 6 * this.count);
      gl.disable(gl.BLEND);

      gl.bindFramebuffer(gl.FRAMEBUFFER, null);
      gl.useProgram(this.copy);
      gl.bindTexture(gl.TEXTURE_2D, target.texture);
      gl.uniform1i(gl.getUniformLocation(this.copy, 'u_image'), 0);
      gl.drawArrays(gl.TRIANGLES, 0, 3);
      gl.finish();
      return { sortMs: t1 - t0, drawMs: performance.now() - t1 };
    }
  }

  // The server's orbit camera (core/render/camera.cc OrbitCamera, placed by ViewerModel.framing).
  function OrbitCamera(framing, orbit, width, height) {
    const radius = framing.radius * (orbit.radius || 1), target = framing.target;
    const cp = Math.cos(orbit.pitch), sp = Math.sin(orbit.pitch), cy = Math.cos(orbit.yaw), sy = Math.sin(orbit.yaw);
    const direction = [cp * sy, sp, cp * cy];
    const position = target.map((t, i) => t + radius * direction[i]);
    const f = [-direction[0], -direction[1], -direction[2]];  // towards the target (unit)
    let x = [-f[2], 0, f[0]];                                  // forward × (0, 1, 0)
    const xn = Math.hypot(x[0], x[2]);
    x = xn > 1e-12 ? [x[0] / xn, 0, x[2] / xn] : [cy, 0, -sy];
    const y = [f[1] * x[2] - f[2] * x[1], f[2] * x[0] - f[0] * x[2], f[0] * x[1] - f[1] * x[0]];
    const rows = [x, y, f];
    const m = [];
    for (const r of rows) m.push(r[0], r[1], r[2], -(r[0] * position[0] + r[1] * position[1] + r[2] * position[2]));
    m.push(0, 0, 0, 1);
    const focal = framing.normalized_focal;
    return { width, height, fx: focal * width, fy: focal * height, cx: 0.5 * width, cy: 0.5 * height, worldToCamera: m };
  }

  globalThis.SplatView = SplatView;
  globalThis.SplatView.OrbitCamera = OrbitCamera;
})();
