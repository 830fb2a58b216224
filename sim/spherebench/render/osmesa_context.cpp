#include "spherebench/render/osmesa_context.h"

#include <GL/osmesa.h>

#include <stdexcept>
#include <string>

namespace sb::sim {

OsMesaContext::OsMesaContext(int width_px, int height_px)
    : buffer_(static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px) * 4u),
      width_px_(width_px),
      height_px_(height_px) {
  if (width_px <= 0 || height_px <= 0) {
    throw std::runtime_error("OSMesa: buffer size must be positive, got " + std::to_string(width_px) +
                             "x" + std::to_string(height_px));
  }
  context_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 8, 0, nullptr);
  if (context_ == nullptr) throw std::runtime_error("OSMesa: OSMesaCreateContextExt failed");
  make_current();
}

OsMesaContext::~OsMesaContext() {
  if (context_ == nullptr) return;
  // Unbind first: Mesa frees the framebuffer of a bound context only when it is released.
  if (OSMesaGetCurrentContext() == static_cast<::OSMesaContext>(context_)) {
    OSMesaMakeCurrent(nullptr, nullptr, GL_UNSIGNED_BYTE, 0, 0);
  }
  OSMesaDestroyContext(static_cast<::OSMesaContext>(context_));
}

void OsMesaContext::make_current() {
  if (!OSMesaMakeCurrent(static_cast<::OSMesaContext>(context_), buffer_.data(), GL_UNSIGNED_BYTE,
                         width_px_, height_px_)) {
    throw std::runtime_error("OSMesa: OSMesaMakeCurrent failed");
  }
}

}  // namespace sb::sim
