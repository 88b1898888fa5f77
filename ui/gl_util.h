#pragma once
// Small OpenGL helpers: shader programs, an offscreen target (colour texture + depth), textures.
#include "ui/gl.h"

#include <string>

namespace lcnp::ui {

/// Compiles and links a vertex + fragment program; throws std::runtime_error with the log.
GLuint makeProgram(const char* vertexSrc, const char* fragmentSrc);

/// A framebuffer with an RGBA8 colour texture and a depth renderbuffer, resized on demand.
struct RenderTarget {
  GLuint fbo = 0, colour = 0, depth = 0;
  int width = 0, height = 0;
  /// (Re)creates the attachments when the size changed; binds the framebuffer and sets the viewport.
  void begin(int w, int h);
  /// Binds the default framebuffer again.
  void end();
  void release();
};

/// An RGBA8 texture updated in place; nearest filtering so cells stay crisp.
struct Texture {
  GLuint id = 0;
  int width = 0, height = 0;
  void upload(int w, int h, const unsigned char* rgba);
  void release();
};

} // namespace lcnp::ui
