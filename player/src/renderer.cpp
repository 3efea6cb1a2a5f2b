#include <algorithm>
#include <opencv2/photo.hpp>

#include "renderer_impl.h"

namespace fapkit {

using namespace render_gl;

bool RenderOptions::IsValid(std::string* why) const {
  auto fail = [&](const char* w) {
    if (why) *why = w;
    return false;
  };
  if (width < 16 || height < 16 || width > 8192 || height > 8192)
    return fail("output size must be within 16..8192 pixels per side");
  if (perspective && !(fov_deg > 1 && fov_deg < 170))
    return fail("field of view must be within 1..170 degrees");
  if ((image_width > 0) != (image_height > 0))
    return fail("image size needs both width and height");
  return true;
}

void Renderer::Impl::set_camera(const RenderOptions& o) {
  const auto f = [](double v) { return static_cast<float>(v); };
  const double aspect = static_cast<double>(o.width) / o.height;
  // What is drawn: the head (without its neck, for framing) or the control mesh.
  const Vertices& drawn = use_head ? head.neutral : model.vertices;
  const double zmin = drawn.col(2).minCoeff(), zmax = drawn.col(2).maxCoeff();
  const double depth = std::max(1e-6, zmax - zmin);
  glm::mat4 proj{1.0f};
  if (o.image_width > 0) {
    // Image coordinates in pixels of the photo with y negated (shape = (x, −y, z), so
    // that +y is up as FAPs expect): the photo spans x ∈ [0, W], y ∈ [−H, 0].
    const double iw = o.view_half_height > 0 ? 2 * o.view_half_height * aspect : o.image_width;
    const double ih = o.view_half_height > 0 ? 2 * o.view_half_height : o.image_height;
    // The whole photo, or the window view_center ± view_half_height (y-up pixels).
    const double x0 = o.view_half_height > 0 ? o.view_center[0] - iw / 2 : 0;
    const double y0 = o.view_half_height > 0 ? o.view_center[1] + ih / 2 : 0;
    double l = x0, r = x0 + iw, t = y0, b = y0 - ih;
    if (iw / ih > aspect) {
      const double extra = (iw / aspect - ih) / 2;
      t += extra, b -= extra;
    } else {
      const double extra = (ih * aspect - iw) / 2;
      l -= extra, r += extra;
    }
    mvp = glm::ortho(f(l), f(r), f(b), f(t), f(-(zmax + 2 * depth)), f(-(zmin - 2 * depth)));
    return;
  }
  double cx = o.view_center[0], cy = o.view_center[1];
  double hh = o.view_half_height;
  if (hh <= 0) {
    // Framed on the face (the control mesh), as the paper's figures are, and the top of
    // the head when there is one.
    const Eigen::RowVector3d lo = model.vertices.colwise().minCoeff();
    Eigen::RowVector3d hi = model.vertices.colwise().maxCoeff();
    if (use_head) hi.y() = std::max(hi.y(), head.neutral.col(1).maxCoeff());
    cx = (lo.x() + hi.x()) / 2;
    cy = (lo.y() + hi.y()) / 2;
    hh = 0.55 * std::max(hi.y() - lo.y(), (hi.x() - lo.x()) / aspect);
  }
  if (o.perspective) {
    const double fov = o.fov_deg * M_PI / 180;
    const double dist = hh / std::tan(fov / 2) + zmax;
    const glm::mat4 view = glm::lookAt(glm::vec3(f(cx), f(cy), f(dist)),
                                       glm::vec3(f(cx), f(cy), 0.f), glm::vec3(0.f, 1.f, 0.f));
    mvp = glm::perspective(f(fov), f(aspect), f(std::max(1e-3, dist - zmax - 2 * depth)),
                           f(dist - zmin + 2 * depth)) *
          view;
  } else {
    mvp = glm::ortho(f(cx - hh * aspect), f(cx + hh * aspect), f(cy - hh), f(cy + hh),
                     f(-(zmax + 2 * depth)), f(-(zmin - 2 * depth)));
  }
}

Renderer::Renderer(const FaceModel& model, const RenderOptions& options)
    : impl_(std::make_unique<Impl>()), options_(options) {
  std::string why;
  if (!options_.IsValid(&why)) throw Error("render options: " + why);
  Impl& s = *impl_;
  s.model = model;
  s.use_head = options_.head;
  s.folds = options_.folds;
  if (s.use_head) {
    s.head = build_head(model);
    s.atlas_vertex.assign(s.head.vertex_count(), false);
    for (int v = 0; v < s.head.face_vertices; ++v) s.atlas_vertex[v] = true;
    for (const HeadMesh::Eye& e : s.head.eyes)
      for (int v : e.vertices) s.atlas_vertex[v] = true;
    s.mouth_vertex.assign(s.head.vertex_count(), false);
    for (std::size_t t = 0; t < s.head.triangles.size(); ++t) {
      const HeadPart p = s.head.parts[t];
      if (p == HeadPart::Teeth || p == HeadPart::Tongue || p == HeadPart::Mouth)
        for (int v : s.head.triangles[t]) s.mouth_vertex[v] = true;
    }
    const std::array<const char*, 4> lips = {"2.2", "2.3", "2.4", "2.5"};
    for (std::size_t k = 0; k < lips.size(); ++k)
      if (const auto it = model.fdp.find(lips[k]); it != model.fdp.end() && !it->second.empty())
        s.lips[k] = it->second[0];
  }
  s.create_context(options_);
  s.create_buffers();
  s.create_offscreen(options_);
  if (s.use_head) {
    constexpr int kAtlasPx = 512;  // ≈ 190 texels per eye distance: finer than a 512² frame
    const std::vector<std::uint8_t> rgb = head_skin_atlas(model, s.head, kAtlasPx);
    const cv::Mat atlas(kAtlasPx, kAtlasPx, CV_8UC3, const_cast<std::uint8_t*>(rgb.data()));
    cv::Mat bgr;
    cv::cvtColor(atlas, bgr, cv::COLOR_RGB2BGR);
    s.atlas = upload_texture(0, bgr, false);
  }

  s.edges = mesh_edges(model.triangles);
  for (const auto& [name, vs] : model.fdp)
    s.fdp_vertices.insert(s.fdp_vertices.end(), vs.begin(), vs.end());
  if (auto it = model.fdp.find("3.5"); it != model.fdp.end()) s.pupil[0] = it->second[0];
  if (auto it = model.fdp.find("3.6"); it != model.fdp.end()) s.pupil[1] = it->second[0];
  double irisd = 0;
  try {
    irisd = model.fapu().irisd0;
  } catch (const Error&) {
    irisd = 0;
  }
  s.iris_radius = static_cast<float>(0.5 * irisd * 1.15);
  s.set_camera(options_);
  s.uvs.resize(model.vertex_count(), Eigen::Vector2d::Zero());
}

Renderer::~Renderer() {
  if (impl_ && impl_->ctx) OSMesaDestroyContext(impl_->ctx);
}

std::string Renderer::gl_renderer() const {
  impl_->make_current(options_.width, options_.height);
  const auto* r = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  const auto* v = reinterpret_cast<const char*>(glGetString(GL_VERSION));
  return std::string(r ? r : "?") + ", OpenGL " + (v ? v : "?");
}

Eigen::Vector2d Renderer::project(const Eigen::Vector3d& p) const {
  const glm::vec4 clip =
      impl_->mvp * glm::vec4(static_cast<float>(p.x()), static_cast<float>(p.y()),
                             static_cast<float>(p.z()), 1.0f);
  const double x = clip.x / clip.w, y = clip.y / clip.w;
  return {(x + 1) / 2 * options_.width, (1 - y) / 2 * options_.height};
}

void Renderer::set_texture(const cv::Mat& bgr, const std::vector<Eigen::Vector2d>& uv_top_down) {
  Impl& s = *impl_;
  s.make_current(options_.width, options_.height);
  if (bgr.empty()) {
    s.textured = false;
    return;
  }
  if (static_cast<int>(uv_top_down.size()) != s.model.vertex_count())
    throw Error("texture needs one UV per vertex (" + std::to_string(s.model.vertex_count()) +
                "), got " + std::to_string(uv_top_down.size()));
  s.texture = upload_texture(s.texture, bgr);
  s.uvs = uv_top_down;
  if (s.use_head) s.head_uvs = s.head.carry_uvs(uv_top_down);
  s.textured = true;
}

void Renderer::set_background(const cv::Mat& bgr) {
  Impl& s = *impl_;
  s.make_current(options_.width, options_.height);
  if (bgr.empty()) {
    if (s.background_texture) glDeleteTextures(1, &s.background_texture);
    s.background_texture = 0;
    return;
  }
  s.background_texture = upload_texture(s.background_texture, bgr);
}

// The head is drawn indexed: one record per head vertex (5 617 for the built-in head)
// instead of one per triangle corner; llvmpipe shades each vertex once.
// Compressed skin darkens by up to kFoldDepth: the folds and wrinkles it makes. A photo
// carries its own light and the person's own lines, so on it by less: at 0.45 the played
// face's dlib landmarks drift (resynth on cap13_edit2 0.74 against 0.69 without folds), at
// 0.2 they hold (0.70), and face-api reads the fitted target's expressions as well or better.
//
// The teeth and tongue sit in the lips' shadow until the lips part: lit fully from a gap of
// kLitGap of the mouth's width (about 7 mm on a 50 mm mouth), kShutLight at none. Lit
// regardless, lips a pixel apart showed a white line of teeth where the person's were shut
// (cap12_edit: dlib read them parted by 0.05 of the inter-ocular distance where the video's
// were at 0.015).
float Renderer::Impl::mouth_light(const Vertices& control) const {
  constexpr double kLitGap = 0.15, kShutLight = 0.2;
  if (std::find(lips.begin(), lips.end(), -1) != lips.end()) return 1.f;
  const Eigen::Vector3d upper = control.row(lips[0]), lower = control.row(lips[1]);
  const double width = (control.row(lips[2]) - control.row(lips[3])).norm();
  if (!(width > 0)) return 1.f;
  const double x = std::clamp((lower - upper).norm() / (kLitGap * width), 0.0, 1.0);
  return static_cast<float>(kShutLight + (1 - kShutLight) * x * x * (3 - 2 * x));
}

void Renderer::Impl::head_records(const Vertices& control) {
  constexpr float kFoldDepth = 0.45f, kPhotoFoldDepth = 0.2f, kFoldFrom = 0.02f, kFoldFull = 0.15f;
  // The nasolabial folds (HeadMesh::nasolabial_depth), at full depth; on a photo, in the
  // same proportion as the folds of compression.
  constexpr float kNasolabial = 0.5f, kPhotoNasolabial = kNasolabial * kPhotoFoldDepth / kFoldDepth;
  const Vertices shape = head.shape(control);
  const float in_mouth = mouth_light(control);
  const Vertices normals = vertex_normals(shape, head.triangles);
  const std::vector<float> compressed = folds ? head.compression(shape) : std::vector<float>{};
  const std::vector<float> nasolabial =
      folds ? head.nasolabial_depth(control) : std::vector<float>{};
  for (int v = 0; v < head.vertex_count(); ++v) {
    VertexRecord r{};
    const bool photo = textured && v < head.face_vertices;
    float shade = 1.f;
    if (v < static_cast<int>(compressed.size())) {
      const float x = std::clamp((compressed[v] - kFoldFrom) / (kFoldFull - kFoldFrom), 0.f, 1.f);
      shade = 1.f - (photo ? kPhotoFoldDepth : kFoldDepth) * x * x * (3 - 2 * x);
    }
    if (v < static_cast<int>(nasolabial.size()))
      shade *= 1.f - (photo ? kPhotoNasolabial : kNasolabial) * nasolabial[v];
    if (mouth_vertex[v]) shade *= in_mouth;
    for (int k = 0; k < 3; ++k) {
      r.pos[k] = static_cast<float>(shape(v, k));
      r.normal[k] = static_cast<float>(normals(v, k));
      r.colour[k] = (photo ? 1.f : head.colours[v][k]) * shade;  // the photo's: a shade only
    }
    const Eigen::Vector2d& uv = photo ? head_uvs[v] : head.atlas_uvs[v];
    r.uv[0] = static_cast<float>(uv.x());
    r.uv[1] = static_cast<float>(uv.y());
    r.material = photo ? 0.f : atlas_vertex[v] ? 1.f : 2.f;
    records.push_back(r);
  }
  if (indices_textured != static_cast<int>(textured)) {
    indices.clear();
    for (std::size_t t = 0; t < head.triangles.size(); ++t)
      if (drawn_with(head.parts[t], textured))
        for (int v : head.triangles[t]) indices.push_back(static_cast<std::uint32_t>(v));
    glBindVertexArray(face_vao);
    glBindBuffer(GL_ELEMENT_ARRAY_BUFFER, face_ibo);
    glBufferData(GL_ELEMENT_ARRAY_BUFFER,
                 static_cast<GLsizeiptr>(indices.size() * sizeof(std::uint32_t)), indices.data(),
                 GL_STATIC_DRAW);
    indices_textured = static_cast<int>(textured);
  }
}

void Renderer::Impl::control_records(const Vertices& shape) {
  const Vertices normals = vertex_normals(shape, model.triangles);
  auto push = [&](int v, float material, const Eigen::Vector3d* override_pos = nullptr) {
    VertexRecord r{};
    const Eigen::Vector3d p = override_pos ? *override_pos : Eigen::Vector3d(shape.row(v));
    for (int k = 0; k < 3; ++k) {
      r.pos[k] = static_cast<float>(p[k]);
      r.normal[k] = static_cast<float>(normals(v, k));
      r.colour[k] = 1.f;
    }
    r.uv[0] = static_cast<float>(uvs[v].x());
    r.uv[1] = static_cast<float>(uvs[v].y());
    r.material = material;
    records.push_back(r);
  };
  for (std::size_t t = 0; t < model.triangles.size(); ++t) {
    const Region region = model.regions.empty() ? Region::Skin : model.regions[t];
    const float material = region == Region::Eye ? 4.f : region == Region::Lip ? 6.f : 3.f;
    for (int v : model.triangles[t]) push(v, material);
  }
  // Mouth interior: a fan over the inner-lip contour, set back behind the lips.
  const auto& loop = model.mouth_loop;
  if (loop.size() < 3) return;
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (int v : loop) centre += shape.row(v).transpose();
  centre /= static_cast<double>(loop.size());
  double width = 0;
  for (int v : loop) width = std::max(width, (shape.row(v).transpose() - centre).norm());
  const Eigen::Vector3d back(0, 0, -0.6 * width);
  const Eigen::Vector3d centre_back = centre + back;
  for (std::size_t i = 0; i < loop.size(); ++i) {
    const int a = loop[i], b = loop[(i + 1) % loop.size()];
    const Eigen::Vector3d pa = shape.row(a).transpose() + 0.5 * back;
    const Eigen::Vector3d pb = shape.row(b).transpose() + 0.5 * back;
    push(a, 5, &centre_back);
    push(a, 5, &pa);
    push(b, 5, &pb);
  }
}

void Renderer::Impl::draw_background(const RenderOptions& o) {
  if (!background_texture) return;
  glDisable(GL_DEPTH_TEST);
  glUseProgram(background_program);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, background_texture);
  glUniform1i(glGetUniformLocation(background_program, "u_texture"), 0);
  glUniform1i(glGetUniformLocation(background_program, "u_image_mode"), o.image_width > 0 ? 1 : 0);
  glUniform2f(glGetUniformLocation(background_program, "u_image_size"),
              static_cast<float>(o.image_width), static_cast<float>(o.image_height));
  glUniformMatrix4fv(glGetUniformLocation(background_program, "u_mvp"), 1, GL_FALSE,
                     glm::value_ptr(mvp));
  glBindVertexArray(bg_vao);
  glDrawArrays(GL_TRIANGLE_STRIP, 0, 4);
}

void Renderer::Impl::draw_face(const RenderOptions& o, const Vertices& shape) {
  glEnable(GL_DEPTH_TEST);
  glDepthFunc(GL_LESS);
  glEnable(GL_POLYGON_OFFSET_FILL);
  glPolygonOffset(1, 1);
  glUseProgram(face_program);
  auto uniform = [&](const char* name) { return glGetUniformLocation(face_program, name); };
  glUniformMatrix4fv(uniform("u_mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
  glUniform1i(uniform("u_textured"), textured ? 1 : 0);
  glUniform1i(uniform("u_lighting"), o.lighting ? 1 : 0);
  glUniform1i(uniform("u_texture"), 0);
  glUniform1i(uniform("u_atlas"), 1);
  const Eigen::Vector3f light = Eigen::Vector3f(0.25f, 0.35f, 1.0f).normalized();
  glUniform3f(uniform("u_light"), light.x(), light.y(), light.z());
  float pupils[4] = {1e9f, 1e9f, 1e9f, 1e9f};
  for (int e = 0; e < 2; ++e)
    if (pupil[e] >= 0) {
      const auto p = model.fdp_position(e == 0 ? "3.5" : "3.6", shape);
      pupils[2 * e] = static_cast<float>(p->x());
      pupils[2 * e + 1] = static_cast<float>(p->y());
    }
  glUniform2fv(uniform("u_pupil"), 2, pupils);
  glUniform1f(uniform("u_iris_radius"), iris_radius);
  glActiveTexture(GL_TEXTURE0);
  glBindTexture(GL_TEXTURE_2D, textured ? texture : 0);
  glActiveTexture(GL_TEXTURE1);
  glBindTexture(GL_TEXTURE_2D, atlas);
  glBindVertexArray(face_vao);
  glBindBuffer(GL_ARRAY_BUFFER, face_vbo);
  glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(records.size() * sizeof(VertexRecord)),
               records.data(), GL_STREAM_DRAW);
  if (use_head) {
    // A closed, consistently wound head: its back faces are hidden anyway, and llvmpipe
    // drops them before rasterising.
    if (head.consistent) glEnable(GL_CULL_FACE);
    glDrawElements(GL_TRIANGLES, static_cast<GLsizei>(indices.size()), GL_UNSIGNED_INT, nullptr);
  } else {
    glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(records.size()));
  }
  glDisable(GL_CULL_FACE);
  glDisable(GL_POLYGON_OFFSET_FILL);
  glActiveTexture(GL_TEXTURE0);
}

void Renderer::Impl::draw_overlays(const RenderOptions& o, const Vertices& shape) {
  if (!o.wireframe && !o.fdp_points) return;
  glUseProgram(flat_program);
  glUniformMatrix4fv(glGetUniformLocation(flat_program, "u_mvp"), 1, GL_FALSE, glm::value_ptr(mvp));
  glBindVertexArray(flat_vao);
  glBindBuffer(GL_ARRAY_BUFFER, flat_vbo);
  auto draw = [&](const std::vector<float>& xyz, GLenum mode, std::array<float, 4> colour) {
    glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(xyz.size() * sizeof(float)), xyz.data(),
                 GL_STREAM_DRAW);
    glUniform4f(glGetUniformLocation(flat_program, "u_color"), colour[0], colour[1], colour[2],
                colour[3]);
    glDrawArrays(mode, 0, static_cast<GLsizei>(xyz.size() / 3));
  };
  if (o.wireframe) {
    lines.clear();
    for (const auto& e : edges)
      for (int v : e)
        for (int k = 0; k < 3; ++k) lines.push_back(static_cast<float>(shape(v, k)));
    // The control mesh lies on the head's surface: drawn over it, not depth-tested.
    if (use_head) glDisable(GL_DEPTH_TEST);
    draw(lines, GL_LINES, {0.1f, 0.9f, 0.3f, 1});
  }
  if (o.fdp_points) {
    points.clear();
    for (int v : fdp_vertices)
      for (int k = 0; k < 3; ++k) points.push_back(static_cast<float>(shape(v, k)));
    glEnable(GL_PROGRAM_POINT_SIZE);
    glUniform1f(glGetUniformLocation(flat_program, "u_point_size"),
                std::max(3.0f, static_cast<float>(o.height) / 120.f));
    glDisable(GL_DEPTH_TEST);
    draw(points, GL_POINTS, {1.0f, 0.2f, 0.2f, 1});
  }
}

cv::Mat Renderer::render(const Vertices& shape) {
  Impl& s = *impl_;
  if (shape.rows() != s.model.vertex_count())
    throw Error("render: shape has " + std::to_string(shape.rows()) + " vertices, the model " +
                std::to_string(s.model.vertex_count()));
  s.make_current(options_.width, options_.height);
  s.records.clear();
  if (s.use_head) {
    s.head_records(shape);
  } else {
    s.control_records(shape);
  }
  glBindFramebuffer(GL_FRAMEBUFFER, s.fbo);
  const auto& bg = options_.background;
  glViewport(0, 0, options_.width, options_.height);
  glClearColor(bg[0], bg[1], bg[2], 1);
  glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
  glDisable(GL_CULL_FACE);
  s.draw_background(options_);
  s.draw_face(options_, shape);
  s.draw_overlays(options_, shape);
  s.resolve(options_);
  glFinish();
  const cv::Mat rgba(options_.height, options_.width, CV_8UC4, s.buffer.data());
  cv::Mat bgr;
  cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
  return bgr;
}

cv::Mat background_without_face(const cv::Mat& photo,
                                const std::vector<Eigen::Vector2d>& uv_top_down,
                                const std::vector<Triangle>& triangles) {
  if (photo.empty()) return photo;
  cv::Mat mask = cv::Mat::zeros(photo.size(), CV_8U);
  for (const Triangle& t : triangles) {
    std::array<cv::Point, 3> corners;
    bool inside = true;
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = static_cast<std::size_t>(t[static_cast<std::size_t>(k)]);
      if (v >= uv_top_down.size() || !uv_top_down[v].allFinite()) inside = false;
      if (!inside) break;
      corners[static_cast<std::size_t>(k)] = {
          static_cast<int>(std::lround(uv_top_down[v].x() * photo.cols)),
          static_cast<int>(std::lround(uv_top_down[v].y() * photo.rows))};
    }
    if (inside) cv::fillConvexPoly(mask, corners.data(), 3, 255);
  }
  cv::erode(mask, mask, cv::Mat(), cv::Point(-1, -1), 2);
  if (cv::countNonZero(mask) == 0) return photo;
  cv::Mat bgr = photo, out;
  if (photo.channels() == 4) cv::cvtColor(photo, bgr, cv::COLOR_BGRA2BGR);
  cv::inpaint(bgr, mask, out, 3, cv::INPAINT_TELEA);
  return out;
}

}  // namespace fapkit
