#include "maxinfo/deep/render/offscreen_renderer.hpp"

#include <dlfcn.h>

#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>

namespace maxinfo::deep {
namespace {

constexpr const char* kPackages =
    "install Debian's libegl1, libegl-mesa0, libgl1 and libgl1-mesa-dri (sudo apt-get install "
    "libegl1 libegl-mesa0 libgl1 libgl1-mesa-dri, or scripts/setup.sh)";

// The EGL entry points, from libEGL opened at run time.
struct Egl {
  void* lib = nullptr;
  decltype(&eglGetProcAddress) get_proc = nullptr;
  decltype(&eglGetError) get_error = nullptr;
  decltype(&eglGetDisplay) get_display = nullptr;
  decltype(&eglInitialize) initialize = nullptr;
  decltype(&eglTerminate) terminate = nullptr;
  decltype(&eglChooseConfig) choose_config = nullptr;
  decltype(&eglBindAPI) bind_api = nullptr;
  decltype(&eglCreateContext) create_context = nullptr;
  decltype(&eglDestroyContext) destroy_context = nullptr;
  decltype(&eglMakeCurrent) make_current = nullptr;
  decltype(&eglQueryString) query_string = nullptr;

  template <class F>
  void load(F& f, const char* name) {
    f = reinterpret_cast<F>(dlsym(lib, name));
    if (f == nullptr)
      throw RenderUnavailable(std::string("libEGL.so.1 has no ") + name + " (" + kPackages + ")");
  }
  Egl() {
    // $MAXINFO_EGL names another libEGL (tests use it to see the message of a machine without)
    const char* forced = std::getenv("MAXINFO_EGL");
    const std::string name = forced != nullptr ? forced : "libEGL.so.1";
    lib = dlopen(name.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (lib == nullptr)
      throw RenderUnavailable("cannot render: no " + name + " (" + dlerror() + "); " + kPackages);
    load(get_proc, "eglGetProcAddress");
    load(get_error, "eglGetError");
    load(get_display, "eglGetDisplay");
    load(initialize, "eglInitialize");
    load(terminate, "eglTerminate");
    load(choose_config, "eglChooseConfig");
    load(bind_api, "eglBindAPI");
    load(create_context, "eglCreateContext");
    load(destroy_context, "eglDestroyContext");
    load(make_current, "eglMakeCurrent");
    load(query_string, "eglQueryString");
  }
};

// The first EGL display that initialises: surfaceless, then the first device, then the default.
EGLDisplay open_display(Egl& egl, std::string& platform) {
  const char* ext = egl.query_string(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  const std::string client = ext != nullptr ? ext : "";
  auto has = [&](const char* e) { return client.find(e) != std::string::npos; };
  auto get_platform =
      reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(egl.get_proc("eglGetPlatformDisplayEXT"));
  EGLint major = 0, minor = 0;
  if (get_platform != nullptr && has("EGL_MESA_platform_surfaceless")) {
    EGLDisplay d = get_platform(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
    if (d != EGL_NO_DISPLAY && egl.initialize(d, &major, &minor)) {
      platform = "surfaceless";
      return d;
    }
  }
  auto query_devices =
      reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(egl.get_proc("eglQueryDevicesEXT"));
  if (get_platform != nullptr && query_devices != nullptr && has("EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[4];
    EGLint n = 0;
    if (query_devices(4, devices, &n) && n > 0) {
      EGLDisplay d = get_platform(EGL_PLATFORM_DEVICE_EXT, devices[0], nullptr);
      if (d != EGL_NO_DISPLAY && egl.initialize(d, &major, &minor)) {
        platform = "device";
        return d;
      }
    }
  }
  EGLDisplay d = egl.get_display(EGL_DEFAULT_DISPLAY);
  if (d != EGL_NO_DISPLAY && egl.initialize(d, &major, &minor)) {
    platform = "default display";
    return d;
  }
  throw RenderUnavailable("cannot render: no EGL display could be initialised (EGL error 0x" + [&] {
    char b[16];
    std::snprintf(b, sizeof b, "%x", egl.get_error());
    return std::string(b);
  }() + "); " + kPackages);
}

}  // namespace

int camera_id(const mjModel* model, const std::string& name, const std::string& where) {
  if (name.empty()) return model->ncam > 0 ? 0 : -1;
  const int id = mj_name2id(model, mjOBJ_CAMERA, name.c_str());
  if (id >= 0) return id;
  std::string names;
  for (int i = 0; i < model->ncam; ++i)
    names += (names.empty() ? "" : ", ") + std::string(mj_id2name(model, mjOBJ_CAMERA, i));
  usage_fail(where + ": the model has no such camera; its cameras: " +
             (names.empty() ? "none (the free camera is used without --camera)" : names));
}

struct OffscreenRenderer::Impl {
  Egl egl;
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  mjvScene scene;
  mjvOption option;
  mjvCamera camera;
  mjrContext gl;
  bool scene_made = false, gl_made = false;
  int width = 0, height = 0;
  std::string description;

  ~Impl() {
    if (gl_made) mjr_freeContext(&gl);
    if (scene_made) mjv_freeScene(&scene);
    if (context != EGL_NO_CONTEXT) {
      egl.make_current(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      egl.destroy_context(display, context);
    }
    if (display != EGL_NO_DISPLAY) egl.terminate(display);
  }
};

OffscreenRenderer::OffscreenRenderer(const mjModel* model, int width, int height)
    : impl_(std::make_unique<Impl>()) {
  if (width < 1 || width > 4096 || height < 1 || height > 4096)
    throw Error("OffscreenRenderer: a frame of " + std::to_string(width) + "x" +
                std::to_string(height) + " (expected 1 to 4096 each)");
  Impl& p = *impl_;
  p.width = width;
  p.height = height;
  std::string platform;
  p.display = open_display(p.egl, platform);
  const EGLint attributes[] = {EGL_RED_SIZE,
                               8,
                               EGL_GREEN_SIZE,
                               8,
                               EGL_BLUE_SIZE,
                               8,
                               EGL_ALPHA_SIZE,
                               8,
                               EGL_DEPTH_SIZE,
                               24,
                               EGL_STENCIL_SIZE,
                               8,
                               EGL_COLOR_BUFFER_TYPE,
                               EGL_RGB_BUFFER,
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config;
  EGLint n = 0;
  if (!p.egl.choose_config(p.display, attributes, &config, 1, &n) || n < 1)
    throw RenderUnavailable("cannot render: the EGL display (" + platform +
                            ") offers no RGBA8 + depth configuration for desktop OpenGL; " +
                            kPackages);
  if (!p.egl.bind_api(EGL_OPENGL_API))
    throw RenderUnavailable("cannot render: EGL cannot bind desktop OpenGL; " +
                            std::string(kPackages));
  p.context = p.egl.create_context(p.display, config, EGL_NO_CONTEXT, nullptr);
  if (p.context == EGL_NO_CONTEXT ||
      !p.egl.make_current(p.display, EGL_NO_SURFACE, EGL_NO_SURFACE, p.context))
    throw RenderUnavailable("cannot render: no OpenGL context on the EGL display (" + platform +
                            "); " + kPackages);
  // MuJoCo loads GL's functions through libGL: refuse before it would exit the process.
  using GetString = const unsigned char* (*)(unsigned);
  auto get_string = reinterpret_cast<GetString>(p.egl.get_proc("glGetString"));
  const unsigned char* renderer = get_string != nullptr ? get_string(0x1F01) : nullptr;  // RENDERER
  void* libgl = dlopen("libGL.so.1", RTLD_NOW | RTLD_GLOBAL);
  if (renderer == nullptr || libgl == nullptr)
    throw RenderUnavailable(
        "cannot render: the OpenGL context does not answer (no libGL.so.1 "
        "or GL driver); " +
        std::string(kPackages));
  p.description = platform + ", " + reinterpret_cast<const char*>(renderer);

  // The offscreen buffer's size is the model's vis.global.off{width,height}: set on a copy, so
  // the environment's model stays read-only.
  mjModel* sized = mj_copyModel(nullptr, model);
  sized->vis.global.offwidth = std::max(width, model->vis.global.offwidth);
  sized->vis.global.offheight = std::max(height, model->vis.global.offheight);
  mjv_defaultScene(&p.scene);
  mjv_defaultOption(&p.option);
  mjv_defaultCamera(&p.camera);
  mjr_defaultContext(&p.gl);
  mjv_makeScene(sized, &p.scene, 2000);
  p.scene_made = true;
  mjr_makeContext(sized, &p.gl, mjFONTSCALE_100);
  p.gl_made = true;
  mj_deleteModel(sized);
  mjr_setBuffer(mjFB_OFFSCREEN, &p.gl);
  if (p.gl.currentBuffer != mjFB_OFFSCREEN)
    throw RenderUnavailable("cannot render: MuJoCo's offscreen buffer is not available");
  p.scene.flags[mjRND_SHADOW] = 0;
  p.scene.flags[mjRND_REFLECTION] = 0;
  p.scene.flags[mjRND_SKYBOX] = 0;
}

OffscreenRenderer::~OffscreenRenderer() = default;

const std::string& OffscreenRenderer::description() const {
  return impl_->description;
}

Frame OffscreenRenderer::render(const mjModel* model, const mjData* data, int camera) {
  Impl& p = *impl_;
  p.egl.make_current(p.display, EGL_NO_SURFACE, EGL_NO_SURFACE, p.context);
  if (camera >= 0) {
    p.camera.type = mjCAMERA_FIXED;
    p.camera.fixedcamid = camera;
  } else {
    mjv_defaultFreeCamera(model, &p.camera);
  }
  // mjv_updateScene takes mjData* but, with no perturbation, only reads it.
  mjv_updateScene(model, const_cast<mjData*>(data), &p.option, nullptr, &p.camera, mjCAT_ALL,
                  &p.scene);
  const mjrRect viewport = {0, 0, p.width, p.height};
  mjr_render(viewport, &p.scene, &p.gl);
  Frame f{p.width, p.height,
          std::vector<std::uint8_t>(3 * static_cast<std::size_t>(p.width) *
                                    static_cast<std::size_t>(p.height))};
  std::vector<std::uint8_t> bottom_up(f.rgb.size());
  mjr_readPixels(bottom_up.data(), nullptr, viewport, &p.gl);
  const std::size_t row = 3 * static_cast<std::size_t>(p.width);
  for (int y = 0; y < p.height; ++y)
    std::memcpy(f.rgb.data() + static_cast<std::size_t>(y) * row,
                bottom_up.data() + static_cast<std::size_t>(p.height - 1 - y) * row, row);
  return f;
}

}  // namespace maxinfo::deep
