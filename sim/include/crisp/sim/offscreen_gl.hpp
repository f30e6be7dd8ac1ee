#pragma once
// An OpenGL context without a display or a GPU, for MuJoCo's mjr_* rendering: EGL on Mesa's
// surfaceless platform (llvmpipe), or OSMesa in a build without EGL (offscreenGlKind() says
// which). The context is current on one thread at a time: makeCurrent() moves it to the
// calling thread (the one that renders), release() lets it go.
#include <memory>

namespace crisp::sim {

// "EGL (Mesa surfaceless)" or "OSMesa": what this build renders with.
const char* offscreenGlKind();

class OffscreenGl {
 public:
  // Creates the context and makes it current on the calling thread. Throws std::runtime_error
  // saying which step failed (no EGL device, no OpenGL config, ...).
  OffscreenGl();
  ~OffscreenGl();
  OffscreenGl(const OffscreenGl&) = delete;
  OffscreenGl& operator=(const OffscreenGl&) = delete;

  // Makes the context current on the calling thread (a no-op when it already is); false if
  // the platform refused.
  bool makeCurrent() noexcept;
  void release() noexcept;  // current on no thread (call on the thread it is current on)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace crisp::sim
