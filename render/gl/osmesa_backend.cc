// The OSMesa backend: the only code that includes GL or OSMesa headers. libOSMesa is loaded with
// dlopen when the first context is made, not linked: a run without frames never loads it (nor the
// LLVM it pulls in, ~150 ms of process start), and a missing libosmesa6 is a RenderError, not a
// loader failure before main. The headers only give the types (decltype of each prototype).
#define GL_GLEXT_PROTOTYPES 1
#include <GL/osmesa.h>
#include <GL/gl.h>
#include <GL/glext.h>

#include <dlfcn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <csignal>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <string>
#include <utility>
#include <vector>

#include "render/gl/backend.h"
#include "render/render_error.h"
#include "render/scene/tessellate.h"

namespace dmiasim {

const char* to_string(AntiAlias aa) {
  switch (aa) {
    case AntiAlias::None: return "no antialiasing";
    case AntiAlias::Msaa4: return "4x MSAA";
    case AntiAlias::Supersample2: return "2x supersampling";
    case AntiAlias::Feather: return "feathered edges";
  }
  return "?";
}

namespace {

// Every OSMesa and GL entry point the backend calls, looked up in libOSMesa (which exports the gl*
// symbols itself; PITFALLS: never libGL next to it).
#define DMIASIM_OSMESA_ENTRY_POINTS(X) X(OSMesaCreateContextAttribs) X(OSMesaCreateContextExt) X(OSMesaDestroyContext) X(OSMesaGetCurrentContext) X(OSMesaMakeCurrent)
#define DMIASIM_GL_ENTRY_POINTS(X) X(glAttachShader) X(glBindBuffer) X(glBindFramebuffer) X(glBindRenderbuffer) X(glBindVertexArray) X(glBlendFuncSeparate) X(glBlitFramebuffer) X(glBufferData) X(glCheckFramebufferStatus) X(glClear) X(glClearColor) X(glCompileShader) X(glCreateProgram) X(glCreateShader) X(glDeleteBuffers) X(glDeleteFramebuffers) X(glDeleteProgram) X(glDeleteRenderbuffers) X(glDeleteShader) X(glDeleteVertexArrays) X(glDisable) X(glDrawArrays) X(glEnable) X(glEnableVertexAttribArray) X(glFramebufferRenderbuffer) X(glGenBuffers) X(glGenFramebuffers) X(glGenRenderbuffers) X(glGenVertexArrays) X(glGetError) X(glGetIntegerv) X(glGetProgramInfoLog) X(glGetProgramiv) X(glGetShaderInfoLog) X(glGetShaderiv) X(glGetString) X(glGetUniformLocation) X(glLinkProgram) X(glPixelStorei) X(glReadPixels) X(glRenderbufferStorage) X(glRenderbufferStorageMultisample) X(glScissor) X(glShaderSource) X(glUniform2f) X(glUseProgram) X(glVertexAttribPointer) X(glViewport)

struct Api {
#define X(f) decltype(&::f) f = nullptr;
  DMIASIM_OSMESA_ENTRY_POINTS(X)
  DMIASIM_GL_ENTRY_POINTS(X)
#undef X
  std::string error;  ///< empty when every entry point was found
};

Api load_api() {
  Api a;
  void* lib = nullptr;
  std::string why;
  // DMIASIM_OSMESA_LIBRARY: an OSMesa elsewhere (e.g. an older Mesa in its own prefix).
  const char* chosen = std::getenv("DMIASIM_OSMESA_LIBRARY");
  std::vector<const char*> names = {"libOSMesa.so.8", "libOSMesa.so"};
  if (chosen != nullptr && *chosen != '\0') names = {chosen};
  for (const char* name : names) {
    lib = dlopen(name, RTLD_NOW | RTLD_LOCAL);  // never closed: LLVM does not like being unloaded
    if (lib != nullptr) break;
    const char* e = dlerror();
    if (why.empty() && e != nullptr) why = e;
  }
  if (lib == nullptr) {
    a.error = "OSMesa: cannot load libOSMesa (" + why + "); install libosmesa6, or run with --frames none";
    return a;
  }
#define X(f)                                                                     \
  a.f = reinterpret_cast<decltype(a.f)>(dlsym(lib, #f));                         \
  if (a.f == nullptr && a.error.empty()) a.error = "OSMesa: libOSMesa has no " #f;
  DMIASIM_OSMESA_ENTRY_POINTS(X)
  DMIASIM_GL_ENTRY_POINTS(X)
#undef X
  return a;
}

/// The entry points, loaded once per process on first use (a fact about the installation).
const Api& api() {
  static const Api a = load_api();
  return a;
}


constexpr int kMsaaSamples = 4;  // llvmpipe's maximum

const char* kVertexShader = R"(#version 330 core
layout(location = 0) in vec2 a_pos_px;
layout(location = 1) in vec4 a_rgba;
uniform vec2 u_size_px;
out vec4 v_rgba;
void main() {
  // Image pixels (y down) -> clip space (y up): image row 0 lands on the framebuffer's top row.
  gl_Position = vec4(a_pos_px.x / u_size_px.x * 2.0 - 1.0, 1.0 - a_pos_px.y / u_size_px.y * 2.0, 0.0, 1.0);
  v_rgba = a_rgba;
}
)";

const char* kFragmentShader = R"(#version 330 core
in vec4 v_rgba;
out vec4 o_rgba;
void main() { o_rgba = v_rgba; }
)";

constexpr const char* kNoContext = "OSMesa: could not create an off-screen OpenGL context";
constexpr const char* kNoContextHint = "is libosmesa6 installed and working? check GALLIUM_DRIVER "
                                       "and LIBGL_* in the environment; try LIBGL_DEBUG=verbose";

OSMesaContext create_osmesa_context() {
  const int attribs[] = {OSMESA_FORMAT, OSMESA_RGBA, OSMESA_DEPTH_BITS, 0, OSMESA_STENCIL_BITS, 0,
                         OSMESA_ACCUM_BITS, 0, OSMESA_PROFILE, OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION, 3, OSMESA_CONTEXT_MINOR_VERSION, 3, 0};
  OSMesaContext ctx = api().OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) ctx = api().OSMesaCreateContextExt(OSMESA_RGBA, 0, 0, 0, nullptr);  // legacy call
  return ctx;
}

/// Mesa 22.3's OSMesa dereferences a null screen when no gallium driver loads (e.g. GALLIUM_DRIVER
/// naming a missing one): a SIGSEGV inside OSMesaCreateContextAttribs, not a null return. So the
/// first context of a process is made in a forked child first; a child that crashes becomes a
/// RenderError here. Once per process (it is a fact about the installation, ~15 ms); an empty
/// string means the probe passed (or could not fork, and the real call decides).
const std::string& context_probe_failure() {
  static const std::string failure = [] {
    const pid_t pid = fork();
    if (pid < 0) return std::string();
    if (pid == 0) {
      const rlimit no_core{0, 0};
      setrlimit(RLIMIT_CORE, &no_core);  // a crash here is expected, not worth a core file
      OSMesaContext ctx = create_osmesa_context();
      _exit(ctx != nullptr ? 0 : 1);  // no destructors, no atexit handlers of the parent
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0) {
      if (errno != EINTR) return std::string();
    }
    if (WIFSIGNALED(status)) {
      return std::string(kNoContext) + ": creating one crashed a probe process (signal " +
             std::to_string(WTERMSIG(status)) + ", " + strsignal(WTERMSIG(status)) + "); " + kNoContextHint;
    }
    if (WIFEXITED(status) && WEXITSTATUS(status) != 0) return std::string(kNoContext) + " (" + kNoContextHint + ")";
    return std::string();
  }();
  return failure;
}

/// Owns an OSMesa context and the tiny default framebuffer it must be bound to.
class Context {
 public:
  Context() {
    setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);  // PITFALLS: single-threaded llvmpipe is fastest here
    if (!api().error.empty()) throw RenderError(api().error);  // loaded before the probe forks
    if (const std::string& failure = context_probe_failure(); !failure.empty()) throw RenderError(failure);
    ctx_ = create_osmesa_context();
    if (ctx_ == nullptr) throw RenderError(std::string(kNoContext) + " (" + kNoContextHint + ")");
    buffer_.assign(kSide * kSide * 4, 0);
    make_current();
  }
  ~Context() {
    if (ctx_ != nullptr) api().OSMesaDestroyContext(ctx_);
  }
  Context(const Context&) = delete;
  Context& operator=(const Context&) = delete;

  void make_current() {
    if (api().OSMesaGetCurrentContext() == ctx_) return;
    if (!api().OSMesaMakeCurrent(ctx_, buffer_.data(), GL_UNSIGNED_BYTE, kSide, kSide)) {
      throw RenderError("OSMesa: could not make the context current");
    }
  }

 private:
  static constexpr int kSide = 16;  // we draw into FBOs; the default framebuffer is never used
  OSMesaContext ctx_ = nullptr;
  std::vector<unsigned char> buffer_;
};

/// A GL object name with its delete call; the context must be current when it is destroyed.
template <void (*Delete)(GLuint)>
class Name {
 public:
  Name() = default;
  explicit Name(GLuint id) : id_(id) {}
  ~Name() { reset(); }
  Name(Name&& o) noexcept : id_(std::exchange(o.id_, 0)) {}
  Name& operator=(Name&& o) noexcept {
    if (this != &o) {
      reset();
      id_ = std::exchange(o.id_, 0);
    }
    return *this;
  }
  GLuint get() const { return id_; }
  void reset() {
    if (id_ != 0) Delete(id_);
    id_ = 0;
  }

 private:
  GLuint id_ = 0;
};

void delete_buffer(GLuint id) { api().glDeleteBuffers(1, &id); }
void delete_vertex_array(GLuint id) { api().glDeleteVertexArrays(1, &id); }
void delete_framebuffer(GLuint id) { api().glDeleteFramebuffers(1, &id); }
void delete_renderbuffer(GLuint id) { api().glDeleteRenderbuffers(1, &id); }
void delete_program(GLuint id) { api().glDeleteProgram(id); }
void delete_shader(GLuint id) { api().glDeleteShader(id); }

using Buffer = Name<delete_buffer>;
using VertexArray = Name<delete_vertex_array>;
using Framebuffer = Name<delete_framebuffer>;
using Renderbuffer = Name<delete_renderbuffer>;
using Program = Name<delete_program>;
using Shader = Name<delete_shader>;

void check_gl(const char* where) {
  const GLenum e = api().glGetError();
  if (e != GL_NO_ERROR) {
    throw RenderError(std::string("OpenGL error 0x") + std::to_string(e) + " in " + where);
  }
}

Shader compile(GLenum type, const char* src) {
  Shader s(api().glCreateShader(type));
  api().glShaderSource(s.get(), 1, &src, nullptr);
  api().glCompileShader(s.get());
  GLint ok = 0;
  api().glGetShaderiv(s.get(), GL_COMPILE_STATUS, &ok);
  if (!ok) {
    char log[1024] = "";
    api().glGetShaderInfoLog(s.get(), sizeof log, nullptr, log);
    throw RenderError(std::string("OpenGL shader does not compile: ") + log);
  }
  return s;
}

Program link(const Shader& vs, const Shader& fs) {
  Program p(api().glCreateProgram());
  api().glAttachShader(p.get(), vs.get());
  api().glAttachShader(p.get(), fs.get());
  api().glLinkProgram(p.get());
  GLint ok = 0;
  api().glGetProgramiv(p.get(), GL_LINK_STATUS, &ok);
  if (!ok) {
    char log[1024] = "";
    api().glGetProgramInfoLog(p.get(), sizeof log, nullptr, log);
    throw RenderError(std::string("OpenGL shader program does not link: ") + log);
  }
  return p;
}

/// A colour target: a framebuffer with one RGBA8 renderbuffer, optionally multisampled.
struct Target {
  Framebuffer fbo;
  Renderbuffer colour;
  int width = 0, height = 0, samples = 0;

  void create(int w, int h, int n_samples) {
    colour.reset();
    fbo.reset();
    GLuint id = 0;
    api().glGenRenderbuffers(1, &id);
    colour = Renderbuffer(id);
    api().glBindRenderbuffer(GL_RENDERBUFFER, id);
    if (n_samples > 0) {
      api().glRenderbufferStorageMultisample(GL_RENDERBUFFER, n_samples, GL_RGBA8, w, h);
    } else {
      api().glRenderbufferStorage(GL_RENDERBUFFER, GL_RGBA8, w, h);
    }
    api().glGenFramebuffers(1, &id);
    fbo = Framebuffer(id);
    api().glBindFramebuffer(GL_FRAMEBUFFER, id);
    api().glFramebufferRenderbuffer(GL_FRAMEBUFFER, GL_COLOR_ATTACHMENT0, GL_RENDERBUFFER, colour.get());
    const GLenum status = api().glCheckFramebufferStatus(GL_FRAMEBUFFER);
    if (status != GL_FRAMEBUFFER_COMPLETE) {
      throw RenderError("OpenGL: a " + std::to_string(w) + "x" + std::to_string(h) +
                        " framebuffer is incomplete (status " + std::to_string(status) + ")");
    }
    width = w;
    height = h;
    samples = n_samples;
    check_gl("creating a framebuffer");
  }
};

class OsmesaBackend final : public RenderBackend {
 public:
  explicit OsmesaBackend(const BackendOptions& options) : options_(options) {
    const char* version = reinterpret_cast<const char*>(api().glGetString(GL_VERSION));
    const char* renderer = reinterpret_cast<const char*>(api().glGetString(GL_RENDERER));
    if (version == nullptr) {
      throw RenderError("OSMesa: glGetString returned NULL (is libGL linked next to libOSMesa?)");
    }
    description_ = std::string("OSMesa, OpenGL ") + version + ", " + (renderer ? renderer : "?") +
                   ", " + to_string(options_.antialias);

    const Shader vs = compile(GL_VERTEX_SHADER, kVertexShader);
    program_ = link(vs, compile(GL_FRAGMENT_SHADER, kFragmentShader));
    size_uniform_ = api().glGetUniformLocation(program_.get(), "u_size_px");

    GLuint id = 0;
    api().glGenVertexArrays(1, &id);  // the core profile draws nothing without a VAO
    vao_ = VertexArray(id);
    api().glGenBuffers(1, &id);
    vbo_ = Buffer(id);
    api().glBindVertexArray(vao_.get());
    api().glBindBuffer(GL_ARRAY_BUFFER, vbo_.get());
    api().glEnableVertexAttribArray(0);
    api().glVertexAttribPointer(0, 2, GL_FLOAT, GL_FALSE, sizeof(Vertex), reinterpret_cast<void*>(0));
    api().glEnableVertexAttribArray(1);
    api().glVertexAttribPointer(1, 4, GL_UNSIGNED_BYTE, GL_TRUE, sizeof(Vertex),
                          reinterpret_cast<void*>(offsetof(Vertex, colour)));
    api().glEnable(GL_BLEND);
    api().glBlendFuncSeparate(GL_SRC_ALPHA, GL_ONE_MINUS_SRC_ALPHA, GL_ONE, GL_ONE_MINUS_SRC_ALPHA);
    check_gl("setting up");
  }

  ~OsmesaBackend() override {
    try {
      ctx_.make_current();  // the GL names below are deleted in this context
    } catch (...) {
    }
  }

  void begin(FrameSize size) override {
    if (size.width_px <= 0 || size.height_px <= 0) throw RenderError("frame size must be positive");
    ctx_.make_current();
    if (size.width_px == resolve_.width && size.height_px == resolve_.height) return;
    GLint max_side = 0;
    api().glGetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_side);
    const int scale = options_.antialias == AntiAlias::Supersample2 ? 2 : 1;
    if (size.width_px * scale > max_side || size.height_px * scale > max_side) {
      throw RenderError("frame " + std::to_string(size.width_px) + "x" + std::to_string(size.height_px) +
                        " exceeds the GL limit of " + std::to_string(max_side) + " px");
    }
    resolve_.create(size.width_px, size.height_px, 0);
    switch (options_.antialias) {
      case AntiAlias::None:
      case AntiAlias::Feather: break;
      case AntiAlias::Msaa4: draw_target_.create(size.width_px, size.height_px, kMsaaSamples); break;
      case AntiAlias::Supersample2: draw_target_.create(2 * size.width_px, 2 * size.height_px, 0); break;
    }
  }

  void draw(const Scene& scene) override {
    if (scene.width_px != resolve_.width || scene.height_px != resolve_.height) {
      throw RenderError("scene size differs from the size given to begin()");
    }
    ctx_.make_current();
    const Target& target = multisampled() ? draw_target_ : resolve_;
    api().glViewport(0, 0, target.width, target.height);

    // What does not change between the frames of a run is drawn once into a cached target and
    // copied into each frame (a blit of equal sizes, which llvmpipe does as a copy): the
    // background, the grid and the static map (the leading Grid and StaticCells shapes), the
    // text strip's opaque background, and the legend swatches and scale bar (Overlay) when they
    // lie inside the strip rows. llvmpipe pays per pixel shaded (~40-65 instructions with
    // blending, measured with callgrind) and per 4x4 block a triangle touches; the static map and
    // the strip were a third of a fig7 frame's drawing. The result is the same pixels: the shapes
    // between the static map and the strip are clipped (scissor) to the lattice rows, where the
    // strip never draws, and in the strip rows the opaque strip covered whatever they drew.
    // Single-sample targets only (a blit cannot fill samples).
    const std::size_t first = static_prefix(scene);
    const std::size_t strip = opaque_strip(scene, first);
    const std::size_t cached_end =
        strip < scene.shapes.size() ? (overlay_in_strip(scene, strip) ? scene.shapes.size() : strip + 1) : strip;
    if (!multisampled() && first > 0) {
      if (!cache_matches(scene, first, strip, cached_end)) {
        if (cache_.width != target.width || cache_.height != target.height) cache_.create(target.width, target.height, 0);
        api().glBindFramebuffer(GL_FRAMEBUFFER, cache_.fbo.get());
        clear_and_draw(scene, 0, first);
        if (strip < scene.shapes.size()) draw_shapes(scene, strip, cached_end);
        remember_cache(scene, first, strip, cached_end);
      }
      api().glBindFramebuffer(GL_READ_FRAMEBUFFER, cache_.fbo.get());
      api().glBindFramebuffer(GL_DRAW_FRAMEBUFFER, target.fbo.get());
      api().glBlitFramebuffer(0, 0, cache_.width, cache_.height, 0, 0, target.width, target.height,
                        GL_COLOR_BUFFER_BIT, GL_NEAREST);
      api().glBindFramebuffer(GL_FRAMEBUFFER, target.fbo.get());
      if (strip < scene.shapes.size()) {
        // GL rows count from the bottom: the lattice rows [0, top) of the image are the top rows.
        const int top = static_cast<int>(scene.shapes[strip].points[0].y);
        api().glEnable(GL_SCISSOR_TEST);
        api().glScissor(0, target.height - top, target.width, top);
        draw_shapes(scene, first, strip);
        api().glDisable(GL_SCISSOR_TEST);
        draw_shapes(scene, cached_end, scene.shapes.size());
      } else {
        draw_shapes(scene, first, scene.shapes.size());
      }
    } else {
      api().glBindFramebuffer(GL_FRAMEBUFFER, target.fbo.get());
      clear_and_draw(scene, 0, scene.shapes.size());
    }

    if (multisampled()) {
      api().glBindFramebuffer(GL_READ_FRAMEBUFFER, draw_target_.fbo.get());
      api().glBindFramebuffer(GL_DRAW_FRAMEBUFFER, resolve_.fbo.get());
      api().glBlitFramebuffer(0, 0, draw_target_.width, draw_target_.height, 0, 0, resolve_.width,
                        resolve_.height, GL_COLOR_BUFFER_BIT,
                        options_.antialias == AntiAlias::Supersample2 ? GL_LINEAR : GL_NEAREST);
    }
    check_gl("drawing");
  }

  void read(Image& out) override {
    ctx_.make_current();
    out.width = resolve_.width;
    out.height = resolve_.height;
    out.channels = 4;
    out.bottom_up = true;  // GL's rows start at the bottom
    out.data.resize(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height) * 4);
    api().glBindFramebuffer(GL_READ_FRAMEBUFFER, resolve_.fbo.get());
    api().glPixelStorei(GL_PACK_ALIGNMENT, 1);
    api().glReadPixels(0, 0, out.width, out.height, GL_RGBA, GL_UNSIGNED_BYTE, out.data.data());
    check_gl("reading pixels");
  }

  std::string description() const override { return description_; }

 private:
  void clear_and_draw(const Scene& scene, std::size_t from, std::size_t to) {
    const Rgba bg = scene.background;
    api().glClearColor(bg.r / 255.0f, bg.g / 255.0f, bg.b / 255.0f, bg.a / 255.0f);
    api().glClear(GL_COLOR_BUFFER_BIT);
    draw_shapes(scene, from, to);
  }

  /// Shapes [from, to) of the scene as one batch of triangles into the bound framebuffer.
  void draw_shapes(const Scene& scene, std::size_t from, std::size_t to) {
    vertices_.clear();
    const TessellateOptions topt{options_.antialias == AntiAlias::Feather};
    for (std::size_t i = from; i < to; ++i) tessellate(scene.shapes[i], vertices_, topt);
    if (vertices_.empty()) return;
    api().glUseProgram(program_.get());
    api().glUniform2f(size_uniform_, static_cast<float>(scene.width_px), static_cast<float>(scene.height_px));
    api().glBindVertexArray(vao_.get());
    api().glBindBuffer(GL_ARRAY_BUFFER, vbo_.get());
    api().glBufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices_.size() * sizeof(Vertex)),
                 vertices_.data(), GL_STREAM_DRAW);
    api().glDrawArrays(GL_TRIANGLES, 0, static_cast<GLsizei>(vertices_.size()));
  }

  /// The leading shapes that describe the static picture: the grid and the static map.
  static std::size_t static_prefix(const Scene& scene) {
    std::size_t n = 0;
    while (n < scene.shapes.size() &&
           (scene.shapes[n].kind == DrawKind::Grid || scene.shapes[n].layer == Layer::StaticCells) &&
           scene.shapes[n].kind != DrawKind::Text) {
      ++n;
    }
    return n;
  }

  /// The index of the text strip's background when it can be cached: the first Strip shape, an
  /// opaque axis-aligned rectangle over the whole width from a whole-pixel row to the bottom;
  /// else scene.shapes.size().
  static std::size_t opaque_strip(const Scene& scene, std::size_t from) {
    std::size_t i = from;
    while (i < scene.shapes.size() && scene.shapes[i].layer < Layer::Strip) ++i;
    if (i == scene.shapes.size()) return i;
    const Shape& s = scene.shapes[i];
    if (s.layer != Layer::Strip || s.kind != DrawKind::Polygon || s.colour.a != 255 || s.points.size() != 4) {
      return scene.shapes.size();
    }
    const float top = s.points[0].y, w = static_cast<float>(scene.width_px), h = static_cast<float>(scene.height_px);
    const bool whole_row = top == std::floor(top) && top > 0.0f && top < h;
    const Px want[4] = {{0.0f, top}, {w, top}, {w, h}, {0.0f, h}};  // Builder::rect's corner order
    for (int k = 0; k < 4; ++k) {
      if (s.points[static_cast<std::size_t>(k)].x != want[k].x || s.points[static_cast<std::size_t>(k)].y != want[k].y) {
        return scene.shapes.size();
      }
    }
    return whole_row ? i : scene.shapes.size();
  }

  /// What the cached target holds: the background colour, the static prefix and the strip.
  struct CacheKey {
    Rgba background;
    std::vector<float> numbers;  // per shape: kind, layer, colour, sizes, points
    bool valid = false;
  };
  static void add_numbers(const Shape& g, std::vector<float>& n) {
    const Rgba c = g.colour;
    n.insert(n.end(), {float(static_cast<int>(g.kind)), float(static_cast<int>(g.layer)), float(c.r), float(c.g),
                       float(c.b), float(c.a), float(g.grid_cols), float(g.grid_rows), g.width_px,
                       g.closed ? 1.0f : 0.0f, g.radius_px, float(g.points.size())});
    for (Px p : g.points) n.insert(n.end(), {p.x, p.y});
  }
  /// True when every shape after the strip is text (drawn after readback, not here) or lies inside
  /// the strip rows, its line width, radius and fringe included.
  static bool overlay_in_strip(const Scene& scene, std::size_t strip) {
    const float top = scene.shapes[strip].points[0].y;
    for (std::size_t i = strip + 1; i < scene.shapes.size(); ++i) {
      const Shape& sh = scene.shapes[i];
      if (sh.kind == DrawKind::Text) continue;
      if (sh.kind == DrawKind::Grid || sh.points.empty()) return false;
      float reach = 1.0f;  // the feather fringe
      if (sh.kind == DrawKind::Polyline) reach += (kMiterLimit + 1.0f) * 0.5f * sh.width_px;
      if (sh.kind == DrawKind::Circle) reach += sh.radius_px;
      for (Px p : sh.points) {
        if (!(p.y - reach >= top)) return false;
      }
    }
    return true;
  }
  static void cache_numbers(const Scene& scene, std::size_t count, std::size_t strip, std::size_t end,
                            std::vector<float>& n) {
    n.clear();
    for (std::size_t i = 0; i < count; ++i) add_numbers(scene.shapes[i], n);
    n.push_back(-1.0f);  // then the strip and the overlay drawn with it, or nothing
    for (std::size_t i = strip; i < end && i < scene.shapes.size(); ++i) {
      if (scene.shapes[i].kind != DrawKind::Text) add_numbers(scene.shapes[i], n);
    }
  }
  bool cache_matches(const Scene& scene, std::size_t count, std::size_t strip, std::size_t end) {
    if (!cache_key_.valid || !(cache_key_.background == scene.background) || cache_.width != resolve_.width ||
        cache_.height != resolve_.height) {
      return false;
    }
    cache_numbers(scene, count, strip, end, numbers_);
    return cache_key_.numbers == numbers_;
  }
  void remember_cache(const Scene& scene, std::size_t count, std::size_t strip, std::size_t end) {
    cache_key_.background = scene.background;
    cache_numbers(scene, count, strip, end, cache_key_.numbers);
    cache_key_.valid = true;
  }

  /// Drawn into draw_target_ and blitted into resolve_ (else drawn into resolve_ directly).
  bool multisampled() const {
    return options_.antialias == AntiAlias::Msaa4 || options_.antialias == AntiAlias::Supersample2;
  }

  // Declared first so it is destroyed last, after every GL name below.
  Context ctx_;
  BackendOptions options_;
  std::string description_;
  Program program_;
  GLint size_uniform_ = -1;
  Target cache_;        // background + grid, copied into each frame
  CacheKey cache_key_;
  std::vector<float> numbers_;  // this frame's cache key, compared with cache_key_ (kept: no allocation)
  VertexArray vao_;
  Buffer vbo_;
  Target resolve_;      // single-sample, what read() reads
  Target draw_target_;  // the multisampled or double-size target (unused without antialiasing)
  std::vector<Vertex> vertices_;
};

}  // namespace

std::unique_ptr<RenderBackend> make_osmesa_backend(const BackendOptions& options) {
  return std::make_unique<OsmesaBackend>(options);
}

}  // namespace dmiasim
