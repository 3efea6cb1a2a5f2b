// The renderer's GL set-up: the OSMesa context, shaders, buffers, offscreen targets.
#include "renderer_impl.h"

namespace fapkit {
namespace render_gl {

const char* const kFaceVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
layout(location = 1) in vec3 a_normal;
layout(location = 2) in vec2 a_uv;
layout(location = 3) in float a_material;
layout(location = 4) in vec3 a_colour;
uniform mat4 u_mvp;
out vec3 v_normal;
out vec2 v_uv;
out vec3 v_pos;
out vec3 v_colour;
flat out int v_material;
void main() {
  gl_Position = u_mvp * vec4(a_pos, 1.0);
  v_normal = a_normal;
  v_uv = a_uv;
  v_pos = a_pos;
  v_colour = a_colour;
  v_material = int(a_material + 0.5);
}
)";

// Materials: 0 the photo (unlit, × the vertex colour: the folds' shade), 1 the head's atlas × the vertex colour, lit,
// 2 the vertex colour, lit (no texture read: llvmpipe's are dear); the control mesh drawn
// as it is (RenderOptions::head false): 3 skin, 4 eye, 5 mouth interior, 6 lips,
// textured with the photo when there is one.
const char* const kFaceFragment = R"(#version 330 core
in vec3 v_normal;
in vec2 v_uv;
in vec3 v_pos;
in vec3 v_colour;
flat in int v_material;
uniform sampler2D u_texture;
uniform sampler2D u_atlas;
uniform int u_textured;
uniform int u_lighting;
uniform vec3 u_light;
uniform vec2 u_pupil[2];
uniform float u_iris_radius;
out vec4 frag;
void main() {
  vec3 c;
  bool lit = true;
  if (v_material == 0) {
    c = texture(u_texture, v_uv).rgb * v_colour;
    lit = false;
  } else if (v_material == 1) {
    c = texture(u_atlas, v_uv).rgb * v_colour;
  } else if (v_material == 2) {
    c = v_colour;
  } else if (v_material == 5) {
    frag = vec4(0.16, 0.03, 0.04, 1.0);
    return;
  } else if (u_textured == 1) {
    c = texture(u_texture, v_uv).rgb;
    lit = false;
  } else if (v_material == 4) {
    float d = min(distance(v_pos.xy, u_pupil[0]), distance(v_pos.xy, u_pupil[1]));
    c = d < 0.45 * u_iris_radius ? vec3(0.03) :
        d < u_iris_radius ? vec3(0.28, 0.18, 0.10) : vec3(0.93, 0.91, 0.88);
  } else if (v_material == 6) {
    c = vec3(0.74, 0.42, 0.40);
  } else {
    c = vec3(0.88, 0.70, 0.58);
  }
  if (lit && u_lighting == 1) {
    vec3 n = normalize(v_normal);
    float lambert = abs(dot(n, u_light));
    float h = abs(dot(n, normalize(u_light + vec3(0.0, 0.0, 1.0))));
    float h4 = (h * h) * (h * h), h8 = h4 * h4;
    float spec = h8 * h8 * h8;  // h^24 by multiplying: llvmpipe's pow is a long polynomial
    c = c * (0.32 + 0.68 * lambert) + (v_material <= 2 ? 0.05 * spec : 0.0);
  }
  frag = vec4(c, 1.0);
}
)";

const char* const kFlatVertex = R"(#version 330 core
layout(location = 0) in vec3 a_pos;
uniform mat4 u_mvp;
uniform float u_point_size;
void main() { gl_Position = u_mvp * vec4(a_pos, 1.0); gl_PointSize = u_point_size; }
)";

const char* const kFlatFragment = R"(#version 330 core
uniform vec4 u_color;
out vec4 frag;
void main() { frag = u_color; }
)";

// The background quad: a_pos in [0, 1]² (image u, v down). Full screen, or — for
// fitted faces — the photo's own rectangle through the camera, so it lines up with the
// face textured from the same photo.
const char* const kBackgroundVertex = R"(#version 330 core
layout(location = 0) in vec2 a_pos;
uniform int u_image_mode;
uniform vec2 u_image_size;
uniform mat4 u_mvp;
out vec2 v_uv;
void main() {
  v_uv = a_pos;
  vec2 ndc = vec2(2.0 * a_pos.x - 1.0, 1.0 - 2.0 * a_pos.y);
  if (u_image_mode == 1) {
    vec4 p = u_mvp * vec4(a_pos.x * u_image_size.x, -a_pos.y * u_image_size.y, 0.0, 1.0);
    ndc = p.xy / p.w;
  }
  gl_Position = vec4(ndc, 0.999, 1.0);
}
)";

const char* const kBackgroundFragment = R"(#version 330 core
in vec2 v_uv;
uniform sampler2D u_texture;
out vec4 frag;
void main() { frag = vec4(texture(u_texture, v_uv).rgb, 1.0); }
)";

GLuint compile(GLenum type, const char* src) {
  const GLuint s = glCreateShader(type);
  glShaderSource(s, 1, &src, nullptr);
  glCompileShader(s);
  GLint ok = 0;
  glGetShaderiv(s, GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[2048];
    glGetShaderInfoLog(s, sizeof log, nullptr, log);
    throw Failure(std::string("shader compilation failed: ") + log);
  }
  return s;
}

GLuint program(const char* vs, const char* fs) {
  const GLuint p = glCreateProgram();
  const GLuint v = compile(GL_VERTEX_SHADER, vs), f = compile(GL_FRAGMENT_SHADER, fs);
  glAttachShader(p, v);
  glAttachShader(p, f);
  glLinkProgram(p);
  glDeleteShader(v);
  glDeleteShader(f);
  GLint ok = 0;
  glGetProgramiv(p, GL_LINK_STATUS, &ok);
  if (!ok) throw Failure("shader program failed to link");
  return p;
}

// `mipmaps` for photos, which may be far larger than the frame; the head's atlas is drawn
// near 1:1 and sampled bilinearly (half the texel reads per pixel in llvmpipe).
GLuint upload_texture(GLuint tex, const cv::Mat& bgr, bool mipmaps) {
  if (!tex) glGenTextures(1, &tex);
  cv::Mat img;
  if (bgr.channels() == 4) {
    cv::cvtColor(bgr, img, cv::COLOR_BGRA2BGR);
  } else if (bgr.channels() == 1) {
    cv::cvtColor(bgr, img, cv::COLOR_GRAY2BGR);
  } else {
    img = bgr.isContinuous() ? bgr : bgr.clone();
  }
  if (img.depth() != CV_8U) throw Error("textures must be 8-bit images");
  glBindTexture(GL_TEXTURE_2D, tex);
  glPixelStorei(GL_UNPACK_ALIGNMENT, 1);
  glTexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, img.cols, img.rows, 0, GL_BGR, GL_UNSIGNED_BYTE,
               img.data);
  if (mipmaps) glGenerateMipmap(GL_TEXTURE_2D);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER,
                  mipmaps ? GL_LINEAR_MIPMAP_LINEAR : GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_CLAMP_TO_EDGE);
  glTexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_CLAMP_TO_EDGE);
  return tex;
}

}  // namespace render_gl

using namespace render_gl;

void Renderer::Impl::create_context(const RenderOptions& o) {
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         24,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (!ctx)
    throw Failure(
        "OSMesa could not create an OpenGL 3.3 core context (is Mesa's llvmpipe "
        "installed? Debian package libosmesa6)");
  buffer.resize(static_cast<std::size_t>(o.width) * o.height * 4);
  make_current(o.width, o.height);
  OSMesaPixelStore(OSMESA_Y_UP, 0);  // row 0 of the buffer is the image's top row
  face_program = program(kFaceVertex, kFaceFragment);
  flat_program = program(kFlatVertex, kFlatFragment);
  background_program = program(kBackgroundVertex, kBackgroundFragment);
}

void Renderer::Impl::create_buffers() {
  glGenVertexArrays(1, &face_vao);
  glGenBuffers(1, &face_vbo);
  glGenBuffers(1, &face_ibo);
  glBindVertexArray(face_vao);
  glBindBuffer(GL_ARRAY_BUFFER, face_vbo);
  glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, face_ibo);
  const auto stride = static_cast<GLsizei>(sizeof(VertexRecord));
  auto attribute = [&](GLuint index, GLint size, std::size_t offset) {
    glVertexAttribPointer(index, size, GL_FLOAT, GL_FALSE, stride, reinterpret_cast<void*>(offset));
    glEnableVertexAttribArray(index);
  };
  attribute(0, 3, offsetof(VertexRecord, pos));
  attribute(1, 3, offsetof(VertexRecord, normal));
  attribute(2, 2, offsetof(VertexRecord, uv));
  attribute(3, 1, offsetof(VertexRecord, material));
  attribute(4, 3, offsetof(VertexRecord, colour));

  glGenVertexArrays(1, &flat_vao);
  glGenBuffers(1, &flat_vbo);
  glBindVertexArray(flat_vao);
  glBindBuffer(GL_ARRAY_BUFFER, flat_vbo);
  glVertexAttribPointer(0, 3, GL_FLOAT, GL_FALSE, 3 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);

  glGenVertexArrays(1, &bg_vao);
  glGenBuffers(1, &bg_vbo);
  glBindVertexArray(bg_vao);
  glBindBuffer(GL_ARRAY_BUFFER, bg_vbo);
  const float quad[] = {0, 0, 1, 0, 0, 1, 1, 1};
  glBufferData(GL_ARRAY_BUFFER, sizeof quad, quad, GL_STATIC_DRAW);
  glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, 2 * sizeof(float), nullptr);
  glEnableVertexAttribArray(0);
  glBindVertexArray(0);
}

// Anti-aliasing: the frame is drawn into a multisampled framebuffer and resolved into
// OSMesa's buffer at the end (llvmpipe samples up to GL_MAX_SAMPLES, 4 on Mesa 22). A
// post-pass filter (FXAA) was tried instead: its nine texture reads a pixel cost llvmpipe
// more than the four samples do.
void Renderer::Impl::create_offscreen(const RenderOptions& o) {
  GLint max_samples = 0;
  glGetIntegerv(GL_MAX_SAMPLES, &max_samples);
  if (!o.antialias || max_samples < 2) return;
  const int samples = std::min(4, static_cast<int>(max_samples));
  glGenFramebuffers(1, &fbo);
  glBindFramebuffer(GL_FRAMEBUFFER, fbo);
  glGenRenderbuffers(1, &fbo_colour);
  glBindRenderbuffer(GL_RENDERBUFFER, fbo_colour);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_RGBA8, o.width, o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, fbo_colour);
  glGenRenderbuffers(1, &fbo_depth);
  glBindRenderbuffer(GL_RENDERBUFFER, fbo_depth);
  glRenderbufferStorageMultisample(GL_RENDERBUFFER, samples, GL_DEPTH_COMPONENT24, o.width,
                                   o.height);
  glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_DEPTH_ATTACHMENT, GL_RENDERBUFFER, fbo_depth);
  if (glCheckFramebufferStatus(GL_FRAMEBUFFER) != GL_FRAMEBUFFER_COMPLETE) {
    glDeleteFramebuffers(1, &fbo);
    fbo = 0;  // drawn directly, without anti-aliasing
  }
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

void Renderer::Impl::resolve(const RenderOptions& o) {
  if (!fbo) return;
  glBindFramebuffer(GL_READ_FRAMEBUFFER, fbo);
  glBindFramebuffer(GL_DRAW_FRAMEBUFFER, 0);
  glBlitFramebuffer(0, 0, o.width, o.height, 0, 0, o.width, o.height, GL_COLOR_BUFFER_BIT,
                    GL_NEAREST);
  glBindFramebuffer(GL_FRAMEBUFFER, 0);
}

}  // namespace fapkit
