#pragma once
// Offscreen rendering of a MuJoCo model with MuJoCo's own renderer (mjr_*), headless through EGL:
// Mesa's surfaceless platform (llvmpipe on the CPU, or a GPU's driver), else the first EGL device,
// else the default display. libEGL is opened at run time ($MAXINFO_EGL names another), so nothing
// that does not render needs GL; where no context can be made, RenderUnavailable names the Debian
// packages to install.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "maxinfo/core/error.hpp"

namespace maxinfo::deep {

/// No offscreen GL context could be made (no libEGL, no GL driver, no EGL display).
class RenderUnavailable : public Error {
 public:
  using Error::Error;
};

/// An RGB image, 3 bytes a pixel, rows from top to bottom.
struct Frame {
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgb;
};

/// The id of camera `name` in model; "" picks the model's first camera (-1, MuJoCo's free
/// camera, when it has none). An unknown name is a UsageError that starts with `where` (e.g.
/// "--camera side") and lists the model's cameras.
int camera_id(const mjModel* model, const std::string& name, const std::string& where);

/// One offscreen GL context and MuJoCo scene for frames of width × height of one model. Not
/// thread-safe: its context is current on the thread that made it.
class OffscreenRenderer {
 public:
  /// A context for model's frames (shadows, reflections and skybox off, for speed on a CPU);
  /// width and height in [1, 4096]. Throws RenderUnavailable when no GL context can be made.
  OffscreenRenderer(const mjModel* model, int width, int height);
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  /// The frame of data (a state of model) seen from camera (camera_id's value). data is not
  /// changed: the scene update only reads it.
  Frame render(const mjModel* model, const mjData* data, int camera);

  /// Which EGL platform and GL renderer the context runs on, e.g. "surfaceless, llvmpipe".
  const std::string& description() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace maxinfo::deep
