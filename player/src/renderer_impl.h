#pragma once
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>
#include <GL/glext.h>
#include <GL/osmesa.h>

#include <Eigen/Geometry>
#include <array>
#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/type_ptr.hpp>
#include <glm/mat4x4.hpp>
#include <opencv2/imgproc.hpp>
#include <vector>

#include "fapkit/base/error.h"
#include "fapkit/face/head.h"
#include "fapkit/player/renderer.h"

// The renderer's state and its GL helpers, shared by renderer.cpp (camera, drawing,
// read-back) and renderer_gl.cpp (the context, shaders, buffers and offscreen targets).
// Private to fapkit::player.
namespace fapkit {
namespace render_gl {

// The shaders' sources (renderer_gl.cpp).
extern const char* const kFaceVertex;
extern const char* const kFaceFragment;
extern const char* const kFlatVertex;
extern const char* const kFlatFragment;
extern const char* const kBackgroundVertex;
extern const char* const kBackgroundFragment;

GLuint compile(GLenum type, const char* src);
GLuint program(const char* vs, const char* fs);
GLuint upload_texture(GLuint tex, const cv::Mat& bgr, bool mipmaps = true);

struct VertexRecord {
  float pos[3];
  float normal[3];
  float uv[2];
  float material;
  float colour[3];
};

}  // namespace render_gl

using render_gl::VertexRecord;

struct Renderer::Impl {
  FaceModel model;
  bool use_head = false;
  HeadMesh head;
  OSMesaContext ctx = nullptr;
  std::vector<std::uint8_t> buffer;
  GLuint face_program = 0, flat_program = 0, background_program = 0;
  GLuint face_vao = 0, face_vbo = 0, face_ibo = 0, flat_vao = 0, flat_vbo = 0, bg_vao = 0,
         bg_vbo = 0;
  std::vector<std::uint32_t> indices;  // the head's drawn triangles
  int indices_textured = -1;           // the texture state `indices` were made for
  GLuint texture = 0, background_texture = 0, atlas = 0;
  GLuint fbo = 0, fbo_colour = 0, fbo_depth = 0;  // multisampled, when anti-aliased
  bool textured = false;
  std::vector<Eigen::Vector2d> uvs;         // top-down, per control vertex (photo)
  std::vector<Eigen::Vector2d> head_uvs;    // the photo's, per head vertex
  std::vector<bool> atlas_vertex;           // the face's and eyeballs': coloured by the atlas
  std::vector<bool> mouth_vertex;           // teeth, tongue, cavity: in the lips' shadow
  std::array<int, 4> lips{-1, -1, -1, -1};  // control vertices of FDP 2.2, 2.3, 2.4, 2.5
  bool folds = true;                        // RenderOptions::folds
  std::vector<VertexRecord> records;
  std::vector<float> lines, points;
  std::vector<std::array<int, 2>> edges;
  std::vector<int> fdp_vertices;
  glm::mat4 mvp{1.0f};
  float iris_radius = 0;
  int pupil[2] = {-1, -1};

  void make_current(int w, int h) {
    if (!OSMesaMakeCurrent(ctx, buffer.data(), GL_UNSIGNED_BYTE, w, h))
      throw Failure("OSMesaMakeCurrent failed");
  }
  void create_context(const RenderOptions& o);
  void create_buffers();
  void create_offscreen(const RenderOptions& o);
  void resolve(const RenderOptions& o);
  void set_camera(const RenderOptions& o);
  void head_records(const Vertices& shape);
  float mouth_light(const Vertices& control) const;  // the teeth's light: how far the lips part
  void control_records(const Vertices& shape);
  void draw_background(const RenderOptions& o);
  void draw_face(const RenderOptions& o, const Vertices& shape);
  void draw_overlays(const RenderOptions& o, const Vertices& shape);
};

}  // namespace fapkit
