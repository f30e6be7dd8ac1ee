#include "crisp/sim/offscreen_gl.hpp"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#if CRISP_RENDER_EGL
#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <mutex>
#elif CRISP_RENDER_OSMESA
#include <GL/osmesa.h>

#include <vector>
#endif

namespace crisp::sim {

#if CRISP_RENDER_EGL

const char* offscreenGlKind() { return "EGL (Mesa surfaceless)"; }

namespace {

// The surfaceless display is one per process, shared by every context made on it: initialized
// by the first and terminated after the last, or a renderer going away would take the contexts
// of the others (a second simulator in the same process) with it.
std::mutex display_mutex;
int display_users = 0;

}  // namespace

struct OffscreenGl::Impl {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
  bool initialized = false;  // counted in display_users
  // Also when the constructor throws after eglInitialize.
  ~Impl() {
    if (context != EGL_NO_CONTEXT) {
      if (eglGetCurrentContext() == context)
        eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display, context);
    }
    if (!initialized) return;
    std::lock_guard<std::mutex> lock(display_mutex);
    if (--display_users == 0) eglTerminate(display);
  }
};

namespace {

[[noreturn]] void eglFailure(const char* step) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04x", static_cast<unsigned>(eglGetError()));
  throw std::runtime_error(std::string("offscreen rendering (EGL, Mesa surfaceless): ") + step +
                           " failed (EGL error " + code +
                           "; are libegl-mesa0 and libgl1-mesa-dri installed?)");
}

}  // namespace

OffscreenGl::OffscreenGl() : impl_(std::make_unique<Impl>()) {
  // llvmpipe rasterizes on as many threads as there are cores, which then compete with the
  // control loop's: one thread (unless the user chose otherwise) leaves it a core. Measured on 2
  // shared cores, two 224x224 cameras at 30 fps: see README, Cameras.
  setenv("LP_NUM_THREADS", "1", 0);
  // The surfaceless platform needs neither an X server nor a GPU: Mesa renders with llvmpipe.
  const auto get_platform_display = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));
  if (get_platform_display == nullptr) eglFailure("eglGetPlatformDisplayEXT lookup");
  impl_->display =
      get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
  if (impl_->display == EGL_NO_DISPLAY) eglFailure("eglGetPlatformDisplayEXT(surfaceless)");
  {
    std::lock_guard<std::mutex> lock(display_mutex);
    EGLint major = 0, minor = 0;
    if (eglInitialize(impl_->display, &major, &minor) != EGL_TRUE) eglFailure("eglInitialize");
    ++display_users;
    impl_->initialized = true;
  }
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
                               EGL_SURFACE_TYPE,
                               EGL_PBUFFER_BIT,
                               EGL_RENDERABLE_TYPE,
                               EGL_OPENGL_BIT,
                               EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (eglChooseConfig(impl_->display, attributes, &config, 1, &count) != EGL_TRUE || count < 1)
    eglFailure("eglChooseConfig (8-bit RGBA, 24-bit depth, OpenGL)");
  if (eglBindAPI(EGL_OPENGL_API) != EGL_TRUE) eglFailure("eglBindAPI(OpenGL)");
  impl_->context = eglCreateContext(impl_->display, config, EGL_NO_CONTEXT, nullptr);
  if (impl_->context == EGL_NO_CONTEXT) eglFailure("eglCreateContext");
  if (!makeCurrent()) eglFailure("eglMakeCurrent");
}

OffscreenGl::~OffscreenGl() = default;  // Impl lets the context and the display go

bool OffscreenGl::makeCurrent() noexcept {
  if (eglGetCurrentContext() == impl_->context) return true;
  return eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->context) == EGL_TRUE;
}

void OffscreenGl::release() noexcept {
  if (eglGetCurrentContext() == impl_->context)
    eglMakeCurrent(impl_->display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
}

#elif CRISP_RENDER_OSMESA

const char* offscreenGlKind() { return "OSMesa"; }

// OSMesa renders into memory of its own; MuJoCo's offscreen framebuffer is drawn and read
// inside the context, so this buffer only has to exist.
struct OffscreenGl::Impl {
  OSMesaContext context = nullptr;
  std::vector<unsigned char> buffer = std::vector<unsigned char>(4 * 16 * 16);
};

OffscreenGl::OffscreenGl() : impl_(std::make_unique<Impl>()) {
  impl_->context = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 8, nullptr);
  if (impl_->context == nullptr)
    throw std::runtime_error("offscreen rendering (OSMesa): OSMesaCreateContextExt failed");
  if (!makeCurrent())
    throw std::runtime_error("offscreen rendering (OSMesa): OSMesaMakeCurrent failed");
}

OffscreenGl::~OffscreenGl() {
  if (impl_->context != nullptr) OSMesaDestroyContext(impl_->context);
}

bool OffscreenGl::makeCurrent() noexcept {
  if (OSMesaGetCurrentContext() == impl_->context) return true;
  return OSMesaMakeCurrent(impl_->context, impl_->buffer.data(), GL_UNSIGNED_BYTE, 16, 16) ==
         GL_TRUE;
}

void OffscreenGl::release() noexcept {}  // OSMesa contexts move by OSMesaMakeCurrent alone

#else

const char* offscreenGlKind() { return "none"; }

struct OffscreenGl::Impl {};

OffscreenGl::OffscreenGl() {
  throw std::runtime_error(
      "offscreen rendering: this build of crisp has neither EGL nor OSMesa (install libegl-dev "
      "and rebuild)");
}
OffscreenGl::~OffscreenGl() = default;
bool OffscreenGl::makeCurrent() noexcept { return false; }
void OffscreenGl::release() noexcept {}

#endif

}  // namespace crisp::sim
