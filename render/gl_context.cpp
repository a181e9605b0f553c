#include "render/gl_context.hpp"

// epoxy's headers, not the Khronos ones: the two clash in one translation unit.
#include <epoxy/egl.h>
#include <epoxy/gl.h>

#include <dlfcn.h>
#include <link.h>

#include <cstring>
#include <stdexcept>
#include <vector>

namespace dronesim {
namespace {}  // namespace

void pin_gl_drivers() {
#ifdef DRONESIM_SANITIZE
  dl_iterate_phdr(
      [](dl_phdr_info* info, std::size_t, void*) {
        const char* name = info->dlpi_name;
        if (name && (std::strstr(name, "EGL_mesa") || std::strstr(name, "GLX_mesa") || std::strstr(name, "dri") ||
                     std::strstr(name, "gallium") || std::strstr(name, "glapi") || std::strstr(name, "LLVM"))) {
          (void)dlopen(name, RTLD_LAZY | RTLD_NOLOAD | RTLD_NODELETE);
        }
        return 0;
      },
      nullptr);
#endif
}

namespace {

bool try_context(EGLDisplay display, EGLContext& context, std::string& why) {
  EGLint major = 0, minor = 0;
  if (display == EGL_NO_DISPLAY || !eglInitialize(display, &major, &minor)) {
    why = "no display";
    return false;
  }
  if (!eglBindAPI(EGL_OPENGL_API)) {
    why = "no desktop OpenGL API";
    eglTerminate(display);
    return false;
  }
  const EGLint config_attribs[] = {EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  eglChooseConfig(display, config_attribs, &config, 1, &count);
  const EGLint context_attribs[] = {
      EGL_CONTEXT_MAJOR_VERSION,           3,       EGL_CONTEXT_MINOR_VERSION, 3, EGL_CONTEXT_OPENGL_PROFILE_MASK,
      EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
  context = eglCreateContext(display, count > 0 ? config : EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT) {
    why = "cannot create an OpenGL 3.3 core context";
    eglTerminate(display);
    return false;
  }
  // Surfaceless: we draw into our own framebuffer object.
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    why = "cannot make the context current without a surface";
    eglDestroyContext(display, context);
    eglTerminate(display);
    return false;
  }
  pin_gl_drivers();
  return true;
}

}  // namespace

HeadlessGl::HeadlessGl() {
  std::string errors;
  const auto attempt = [&](const char* name, EGLDisplay display) {
    std::string why;
    EGLContext ctx = EGL_NO_CONTEXT;
    if (try_context(display, ctx, why)) {
      display_ = display;
      context_ = ctx;
      platform_ = name;
      return true;
    }
    errors += std::string(errors.empty() ? "" : "; ") + name + ": " + why;
    return false;
  };

  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_EXT_platform_device")) {
    EGLDeviceEXT devices[8];
    EGLint n = 0;
    if (eglQueryDevicesEXT(8, devices, &n)) {
      for (EGLint i = 0; i < n; ++i) {
        // Mesa lists its software device too; the surfaceless path below covers that one.
        const char* ext = eglQueryDeviceStringEXT(devices[i], EGL_EXTENSIONS);
        if (ext && std::string(ext).find("EGL_MESA_device_software") != std::string::npos) continue;
        if (attempt("EGL device", eglGetPlatformDisplayEXT(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr))) return;
      }
    }
  }
  if (epoxy_has_egl_extension(EGL_NO_DISPLAY, "EGL_MESA_platform_surfaceless") &&
      attempt("Mesa surfaceless", eglGetPlatformDisplayEXT(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr))) {
    return;
  }
  if (attempt("default display", eglGetDisplay(EGL_DEFAULT_DISPLAY))) return;
  throw std::runtime_error("no headless OpenGL 3.3 context (" + errors + "); install libegl1 and libgl1-mesa-dri for software rendering");
}

HeadlessGl::~HeadlessGl() {
  if (!display_) return;
  eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
  eglDestroyContext(display_, context_);
  eglTerminate(display_);
}

std::string HeadlessGl::describe() const {
  const auto str = [](GLenum e) {
    const auto* s = glGetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  return platform_ + ": " + str(GL_VENDOR) + " | " + str(GL_RENDERER) + " | " + str(GL_VERSION);
}

}  // namespace dronesim
