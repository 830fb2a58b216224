// RAII off-screen OpenGL context (OSMesa, software llvmpipe): no display, no GPU.
//
// The context is created and made current in the constructor, before any mjr_makeContext, and
// destroyed with the object. One context per thread; it owns its RGBA colour buffer.
#pragma once

#include <cstdint>
#include <vector>

namespace sb::sim {

class OsMesaContext {
 public:
  // Throws std::runtime_error when OSMesa cannot create or bind the context.
  OsMesaContext(int width_px, int height_px);
  ~OsMesaContext();
  OsMesaContext(const OsMesaContext&) = delete;
  OsMesaContext& operator=(const OsMesaContext&) = delete;

  int width_px() const { return width_px_; }
  int height_px() const { return height_px_; }
  // Re-binds this context to the calling thread.
  void make_current();

 private:
  void* context_ = nullptr;  // OSMesaContext, kept opaque so GL headers stay in the source
  std::vector<std::uint8_t> buffer_;
  int width_px_ = 0, height_px_ = 0;
};

}  // namespace sb::sim
