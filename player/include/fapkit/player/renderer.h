// Headless rendering of a face mesh with OSMesa (Mesa's off-screen llvmpipe): no
// window, no X server, no GPU.
//
// One Renderer owns one GL 3.3 core context and its framebuffer, created once and
// reused for every frame. The face is drawn textured with a photo (UV = the vertex's
// position in that photo) or, without one, in a neutral skin shading with white eyes
// and dark irises; depth-tested, no back-face culling (Candide's winding is
// inconsistent); behind the inner-lip contour a dark mouth interior that shows when the
// lips part. Optional wireframe and FDP-point overlays, orthographic or perspective
// camera, a background colour or image.
#pragma once

#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <string>

#include "fapkit/face/model.h"

namespace fapkit {

struct RenderOptions {
  int width = 512, height = 512;
  bool perspective = false;  // orthographic by default (the paper's frontal view)
  double fov_deg = 20;       // vertical field of view for perspective
  std::array<float, 3> background{0.12f, 0.12f, 0.14f};  // RGB in [0, 1]
  bool wireframe = false;   // mesh edges over the face (the paper's figures)
  bool fdp_points = false;  // FDP points as dots
  bool lighting = true;     // Lambert shading of the untextured face
  // The full head (fapkit/face/head.h): the face refined, skull, eyes, teeth, tongue and
  // mouth. False: the control mesh as it is, flat-shaded per region (what `synth` renders
  // its ground truth with, the paper's look).
  bool head = true;
  bool antialias = true;  // 4 samples a pixel (about 2.5x the frame time on llvmpipe)
  // With the head: skin darkened where the expression compresses it (HeadMesh::compression),
  // the folds and wrinkles a face makes; the photo of a fitted face too.
  bool folds = true;
  // Framing: the part of model space shown, centre and half-height (model units).
  // Zero half-height: framed from the model's neutral bounding box with a margin.
  std::array<double, 2> view_center{0, 0};
  double view_half_height = 0;
  // When > 0, the view is the photo of this size instead: shapes are in its pixels
  // with y negated, (x, −y, z), as fitted faces are animated (see analysis/fitted_face.h).
  // A view_half_height > 0 then crops to view_center ± it, in those same coordinates.
  int image_width = 0, image_height = 0;

  bool IsValid(std::string* why) const;
};

class Renderer {
 public:
  // Creates the OSMesa context; throws fapkit::Error if no GL 3.3 core context can be
  // had (the message says what was asked and what failed).
  Renderer(const FaceModel& model, const RenderOptions& options);
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  // The photo that textures the face (8-bit BGR or BGRA, as OpenCV loads it) with
  // per-vertex UVs in [0,1]² (v down from the image's top row); an empty image removes it.
  void set_texture(const cv::Mat& bgr, const std::vector<Eigen::Vector2d>& uv_top_down);
  // An image behind the face, scaled to the output (empty: the background colour).
  void set_background(const cv::Mat& bgr);

  // Renders the mesh in `shape` (N × 3, the model's topology) and returns the frame
  // (8-bit BGR, height × width). The returned Mat owns its pixels.
  cv::Mat render(const Vertices& shape);

  // Where a model-space point lands in the output image (pixels, x right, y down).
  Eigen::Vector2d project(const Eigen::Vector3d& point) const;

  const RenderOptions& options() const { return options_; }
  std::string gl_renderer() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  RenderOptions options_;
};

// A fitted face's photo as the background it plays over, the face itself filled in from
// around it: the pixels under the model's triangles at their photo UVs (v down), less a
// pixel at the rim so that the face at rest covers them all. Over the photo as it is, a
// face that turns or opens its mouth uncovered a second, still face beside the played one
// (its eyes and nose, which a landmark detector then reads).
cv::Mat background_without_face(const cv::Mat& photo,
                                const std::vector<Eigen::Vector2d>& uv_top_down,
                                const std::vector<Triangle>& triangles);

}  // namespace fapkit
