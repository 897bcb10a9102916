// OSMesa frames and the traverse video. Fixed-function OpenGL into a CPU buffer (link OSMesa
// only, never libGL: frames would come out black).
#include <GL/gl.h>
#include <GL/osmesa.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <opencv2/freetype.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/errors.h"
#include "core/format.h"
#include "core/palette.h"
#include "core/units.h"
#include "kinematics/paths.h"
#include "render/chart.h"
#include "render/png_write.h"
#include "render/render.h"

namespace pipeclimb::render {
namespace {

// OpenCV's FFmpeg writer prints "OpenCV: FFMPEG: tag 0x30385056/'VP80' is not supported with codec
// id 139 and format 'webm / WebM'" (and a "fallback" line) on stderr with fprintf whenever it opens
// a WebM writer: it looks the fourcc up in tables that WebM does not use, although the video is
// fine. While it opens, stderr goes to a temporary file; those lines are dropped and anything
// else written meanwhile (another thread's message) is passed on, in order.
void OpenWebmQuietly(cv::VideoWriter& video, const std::string& path, double fps, cv::Size size) {
  static std::mutex mutex;
  std::lock_guard<std::mutex> lock(mutex);
  const int fourcc = cv::VideoWriter::fourcc('V', 'P', '8', '0');
  std::fflush(stderr);
  FILE* tmp = std::tmpfile();
  const int saved = tmp ? ::dup(STDERR_FILENO) : -1;
  if (saved < 0 || ::dup2(::fileno(tmp), STDERR_FILENO) < 0) {
    if (saved >= 0) ::close(saved);
    if (tmp) std::fclose(tmp);
    video.open(path, fourcc, fps, size);
    return;
  }
  video.open(path, fourcc, fps, size);
  std::fflush(stderr);
  ::dup2(saved, STDERR_FILENO);
  ::close(saved);
  std::rewind(tmp);
  char line[4096];
  while (std::fgets(line, sizeof line, tmp)) {
    const std::string l(line);
    if (l.rfind("OpenCV: FFMPEG: tag ", 0) == 0 || l.rfind("OpenCV: FFMPEG: fallback", 0) == 0)
      continue;
    std::fputs(line, stderr);
  }
  std::fclose(tmp);
}

using network::Vec3;

struct Mesh3 {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> f;
  std::array<float, 4> rgba{0.7f, 0.7f, 0.7f, 1};
  bool cutaway = false;  ///< draw only faces turned away from the camera (see inside a tube)
};

struct Camera {
  Vec3 eye, target, up;
  double fov_deg = 40;
};

void AddBox(Mesh3& m, const Vec3& c, const Vec3& ax, const Vec3& ay, const Vec3& az) {
  // A box centred at c with half-axes ax, ay, az; outward faces.
  int base = static_cast<int>(m.v.size());
  for (int i = 0; i < 8; ++i)
    m.v.push_back(c + ((i & 1) ? ax : -ax) + ((i & 2) ? ay : -ay) + ((i & 4) ? az : -az));
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.f.push_back({base + f[0], base + f[1], base + f[2]});
    m.f.push_back({base + f[0], base + f[2], base + f[3]});
  }
}

class Gl {
 public:
  Gl(int w, int h) : w_(w), h_(h), buf_(static_cast<size_t>(w) * h * 4) {
    ctx_ = OSMesaCreateContextExt(OSMESA_RGBA, 24, 0, 0, nullptr);
    if (!ctx_) throw std::runtime_error("OSMesa: cannot create a context");
    if (!OSMesaMakeCurrent(ctx_, buf_.data(), GL_UNSIGNED_BYTE, w, h))
      throw std::runtime_error("OSMesa: cannot make the context current");
  }
  ~Gl() { OSMesaDestroyContext(ctx_); }

  // Draws the meshes; returns a BGR image and the matrices for projecting labels.
  cv::Mat Render(const std::vector<Mesh3>& meshes, const Camera& cam) {
    glViewport(0, 0, w_, h_);
    glClearColor(1, 1, 1, 1);
    glClear(GL_COLOR_BUFFER_BIT | GL_DEPTH_BUFFER_BIT);
    glEnable(GL_DEPTH_TEST);
    glMatrixMode(GL_PROJECTION);
    glLoadIdentity();
    const double dist = (cam.eye - cam.target).norm();
    near_ = std::max(1.0, 0.02 * dist);
    far_ = 50 * dist + 1e4;
    const double top = near_ * std::tan(units::Rad(0.5 * cam.fov_deg)), right = top * w_ / h_;
    glFrustum(-right, right, -top, top, near_, far_);
    proj_ << near_ / right, 0, 0, 0, 0, near_ / top, 0, 0, 0, 0, -(far_ + near_) / (far_ - near_),
        -2 * far_ * near_ / (far_ - near_), 0, 0, -1, 0;
    // Look-at.
    Vec3 f = (cam.target - cam.eye).normalized();
    Vec3 s = f.cross(cam.up).normalized();
    Vec3 u = s.cross(f);
    view_.setIdentity();
    view_.block<1, 3>(0, 0) = s.transpose();
    view_.block<1, 3>(1, 0) = u.transpose();
    view_.block<1, 3>(2, 0) = -f.transpose();
    view_(0, 3) = -s.dot(cam.eye);
    view_(1, 3) = -u.dot(cam.eye);
    view_(2, 3) = f.dot(cam.eye);
    glMatrixMode(GL_MODELVIEW);
    Eigen::Matrix4d vt = view_;  // column-major as OpenGL wants
    glLoadMatrixd(vt.data());
    // Light from over the viewer's shoulder (in eye space, set after the view matrix).
    glEnable(GL_LIGHTING);
    glEnable(GL_LIGHT0);
    glEnable(GL_NORMALIZE);
    glLightModeli(GL_LIGHT_MODEL_TWO_SIDE, GL_TRUE);
    GLfloat amb[] = {0.35f, 0.35f, 0.35f, 1}, dif[] = {0.75f, 0.75f, 0.75f, 1};
    glLightModelfv(GL_LIGHT_MODEL_AMBIENT, amb);
    glLightfv(GL_LIGHT0, GL_DIFFUSE, dif);
    // Eye space: the viewer looks down -z; light from above-right behind the viewer.
    GLfloat pos[] = {0.4f, 0.6f, 1.0f, 0};
    glPushMatrix();
    glLoadIdentity();
    glLightfv(GL_LIGHT0, GL_POSITION, pos);
    glPopMatrix();
    glEnable(GL_COLOR_MATERIAL);
    glColorMaterial(GL_FRONT_AND_BACK, GL_AMBIENT_AND_DIFFUSE);
    for (const Mesh3& m : meshes) {
      if (m.cutaway) {
        glEnable(GL_CULL_FACE);
        glCullFace(GL_FRONT);
      } else {
        glDisable(GL_CULL_FACE);
      }
      glColor4fv(m.rgba.data());
      glBegin(GL_TRIANGLES);
      for (const auto& t : m.f) {
        const Vec3 &a = m.v[t[0]], &b = m.v[t[1]], &c = m.v[t[2]];
        Vec3 n = (b - a).cross(c - a);
        if (n.norm() < 1e-30) continue;
        glNormal3d(n.x(), n.y(), n.z());
        glVertex3d(a.x(), a.y(), a.z());
        glVertex3d(b.x(), b.y(), b.z());
        glVertex3d(c.x(), c.y(), c.z());
      }
      glEnd();
    }
    glFinish();
    cv::Mat rgba(h_, w_, CV_8UC4, buf_.data());
    cv::Mat bgr, flipped;
    cv::cvtColor(rgba, bgr, cv::COLOR_RGBA2BGR);
    cv::flip(bgr, flipped, 0);  // OpenGL rows run bottom-up
    return flipped;
  }

  // Pixel position of a world point in the last frame (x right, y down).
  cv::Point Project(const Vec3& p) const {
    Eigen::Vector4d c = proj_ * view_ * Eigen::Vector4d(p.x(), p.y(), p.z(), 1);
    if (c.w() <= 0) return {-1, -1};
    return {static_cast<int>((c.x() / c.w() * 0.5 + 0.5) * w_),
            static_cast<int>((0.5 - c.y() / c.w() * 0.5) * h_)};
  }

 private:
  int w_, h_;
  std::vector<unsigned char> buf_;
  OSMesaContext ctx_;
  Eigen::Matrix4d proj_, view_;
  double near_ = 1, far_ = 1e5;
};

// One OSMesa context at a time in the process: every drawing here takes this lock.
std::mutex& GlMutex() {
  static std::mutex m;
  return m;
}

Mesh3 BoreMesh(const geometry::Bore& bore, bool cutaway) {
  const geometry::TriangleMesh& t = bore.RouteMesh();
  Mesh3 m;
  m.v = t.vertices;
  for (size_t i = 0; i < t.faces.size(); ++i)
    if (!t.face_port[i]) m.f.push_back(t.faces[i]);
  m.rgba = {0.78f, 0.80f, 0.84f, 1};
  m.cutaway = cutaway;
  return m;
}

// The robot at a pose: chassis nonagon prism, three modules in their track colours placed by the
// suspension model.
std::vector<Mesh3> RobotMeshes(const network::Route& route, const robot::Robot& robot,
                               const mechanics::PoseState& st, double mu) {
  std::vector<Mesh3> out;
  // The body where the equilibrium puts it: its centre and its (tilted) frame.
  const network::Frame& body = st.body_W;
  const Vec3 c = st.center_W;
  const Vec3 t = body.t;
  Mesh3 chassis;
  chassis.rgba = {0.35f, 0.35f, 0.38f, 1};
  const int n = robot.chassis_sides;
  const double R = robot.chassis_circumradius_mm, L = 0.5 * robot.chassis_length_mm;
  for (int k = 0; k < n; ++k) {
    double a = units::Rad(mu + 60 + 360.0 * k / n);
    Vec3 r = R * (std::cos(a) * body.e1 + std::sin(a) * body.e2);
    chassis.v.push_back(c - L * t + r);
    chassis.v.push_back(c + L * t + r);
  }
  chassis.v.push_back(c - L * t);
  chassis.v.push_back(c + L * t);
  const int cb = 2 * n, cf = 2 * n + 1;
  for (int k = 0; k < n; ++k) {
    int k1 = (k + 1) % n;
    chassis.f.push_back({2 * k, 2 * k1, 2 * k1 + 1});
    chassis.f.push_back({2 * k, 2 * k1 + 1, 2 * k + 1});
    chassis.f.push_back({cb, 2 * k1, 2 * k});
    chassis.f.push_back({cf, 2 * k + 1, 2 * k1 + 1});
  }
  out.push_back(chassis);
  const auto& u = st.u_W;
  const double half = 0.5 * robot.module_length_mm;
  for (int i = 0; i < 3; ++i) {
    const auto& m = st.modules[i];
    // Track surface radius at the module's ends.
    auto rho = [&](double x) {
      return robot.free_radius_mm - mechanics::BarCompression(robot, m, x);
    };
    Mesh3 mod;
    auto rgb = TrackColor(i);
    mod.rgba = {rgb[0] / 255.f, rgb[1] / 255.f, rgb[2] / 255.f, 1};
    const Vec3 side = t.cross(u[i]).normalized();
    const double depth = 22, width = 24;
    // A box bent to follow the bar: build it from its two end sections.
    Vec3 p_rear = c - half * t + (rho(-half) - 0.5 * depth) * u[i];
    Vec3 p_front = c + half * t + (rho(half) - 0.5 * depth) * u[i];
    Vec3 mid = 0.5 * (p_rear + p_front);
    Vec3 along = 0.5 * (p_front - p_rear);
    AddBox(mod, mid, along, width * side, 0.5 * depth * u[i]);
    // The link to the chassis.
    AddBox(mod, c + 0.5 * (R + rho(0) - depth) * u[i], 8 * t, 8 * side,
           0.5 * (rho(0) - depth - R) * u[i]);
    out.push_back(mod);
  }
  return out;
}

Vec3 ViewDirection(const Vec3& t) {
  Vec3 v0 = Vec3(1.0, -1.6, 0.9).normalized();
  Vec3 v = v0 - v0.dot(t) * t;
  if (v.norm() < 1e-3) v = Vec3::UnitY() - Vec3::UnitY().dot(t) * t;
  return (v.normalized() + 0.25 * t).normalized();
}

std::string Num(int i) {
  std::ostringstream os;
  os.width(3);
  os.fill('0');
  os << i;
  return os.str();
}

void WritePng(const cv::Mat& img, const std::filesystem::path& path) {
  WritePngFile(img, path.string());
}

}  // namespace

namespace {
// Hue in degrees, saturation and value in [0, 1] of an 8-bit RGB colour.
cv::Vec3f Hsv(int r, int g, int b) {
  float R = r / 255.f, G = g / 255.f, B = b / 255.f;
  float mx = std::max({R, G, B}), mn = std::min({R, G, B}), d = mx - mn;
  float h = 0;
  if (d > 1e-6f) {
    if (mx == R)
      h = 60 * std::fmod((G - B) / d, 6.f);
    else if (mx == G)
      h = 60 * ((B - R) / d + 2);
    else
      h = 60 * ((R - G) / d + 4);
  }
  if (h < 0) h += 360;
  return {h, mx > 0 ? d / mx : 0, mx};
}
}  // namespace

ImageStats ReadImageStats(const std::string& path,
                          const std::vector<std::array<uint8_t, 3>>& colors, int tol) {
  cv::Mat img = cv::imread(path, cv::IMREAD_COLOR);
  if (img.empty()) throw std::runtime_error("cannot read the image " + path);
  ImageStats st;
  st.width = img.cols;
  st.height = img.rows;
  st.color_pixels.assign(colors.size(), 0);
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      if (p[0] < 245 || p[1] < 245 || p[2] < 245) ++st.non_white;
      int mx = std::max({p[0], p[1], p[2]}), mn = std::min({p[0], p[1], p[2]});
      if (mx - mn < 18 && mx < 240 && mx > 40) ++st.grey;
      // Colour by hue and saturation, so shaded faces of a module still count as its colour.
      const cv::Vec3f hsv = Hsv(p[2], p[1], p[0]);
      for (size_t c = 0; c < colors.size(); ++c) {
        const cv::Vec3f want = Hsv(colors[c][0], colors[c][1], colors[c][2]);
        float dh = std::abs(hsv[0] - want[0]);
        dh = std::min(dh, 360 - dh);
        if (dh <= tol * 0.3f && hsv[1] > 0.45f * want[1] && hsv[2] > 0.12f) ++st.color_pixels[c];
      }
    }
  return st;
}

namespace {

cv::Scalar Bgr(const std::array<uint8_t, 3>& c) { return cv::Scalar(c[2], c[1], c[0]); }

// A scale bar at the bottom left: 1, 2 or 5 x 10^k mm, about a fifth of the picture's width at
// the scene's centre, for a camera that sees 2 x `radius` x 1.05 mm of height there.
void DrawScaleBar(cv::Mat& img, cv::freetype::FreeType2& ft, double radius) {
  const int width = img.cols, height = img.rows;
  const double mm_per_px = 2 * radius * 1.05 / height;
  const double want = 0.2 * width * mm_per_px, unit = std::pow(10, std::floor(std::log10(want)));
  const double len = want / unit >= 5 ? 5 * unit : want / unit >= 2 ? 2 * unit : unit;
  const int px = static_cast<int>(len / mm_per_px);
  const int x0 = 20, y0 = height - 24;
  cv::line(img, {x0, y0}, {x0 + px, y0}, cv::Scalar(0, 0, 0), 2);
  cv::line(img, {x0, y0 - 6}, {x0, y0 + 6}, cv::Scalar(0, 0, 0), 2);
  cv::line(img, {x0 + px, y0 - 6}, {x0 + px, y0 + 6}, cv::Scalar(0, 0, 0), 2);
  ft.putText(img,
             len >= 1000 ? format::Fixed(len / 1000, 0) + " m (at the centre)"
                         : format::Fixed(len, 0) + " mm (at the centre)",
             {x0 + px + 10, y0 + 6}, 15, cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
}

// Labels that never cover one another: Place() puts a boxed label beside its point, moving it up
// or down (with a leader line) when `move`, else refusing it when it would cover one placed.
class Labels {
 public:
  Labels(cv::Mat& img, cv::freetype::FreeType2& ft) : img_(img), ft_(ft) {}
  bool Place(const cv::Point& p, const std::string& text, const cv::Scalar& color, int size,
             bool move) {
    if (p.x < 0 || p.y < 0 || p.x >= img_.cols || p.y >= img_.rows) return false;
    int base = 0;
    const cv::Size sz = ft_.getTextSize(text, size, -1, &base);
    cv::Rect box(p.x + 8, p.y - sz.height - 6, sz.width + 8, sz.height + 10);
    if (box.x + box.width > img_.cols) box.x = std::max(0, p.x - 8 - box.width);  // to the left
    auto hit = [&] {
      return box.y < 0 || box.y + box.height > img_.rows ||
             std::any_of(placed_.begin(), placed_.end(),
                         [&](const cv::Rect& o) { return (o & box).area() > 0; });
    };
    for (int k = 1; hit(); ++k) {
      if (!move || k >= 40) return false;
      const int dy = (k + 1) / 2 * (box.height + 2) * (k % 2 ? 1 : -1);
      box.y = p.y - sz.height - 6 + dy;
    }
    placed_.push_back(box);
    if (std::abs(box.y + box.height / 2 - p.y) > box.height)
      cv::line(img_, p, {box.x, box.y + box.height / 2}, color, 1, cv::LINE_AA);
    cv::rectangle(img_, box, cv::Scalar(255, 255, 255), cv::FILLED);
    cv::rectangle(img_, box, color, 1);
    ft_.putText(img_, text, {box.x + 3, box.y + sz.height + 4}, size, color, -1, cv::LINE_AA, true);
    return true;
  }
  /// Keeps a region free (a legend, a marker).
  void Reserve(const cv::Rect& r) { placed_.push_back(r); }

 private:
  cv::Mat& img_;
  cv::freetype::FreeType2& ft_;
  std::vector<cv::Rect> placed_;
};

}  // namespace

VideoInfo ReadVideoInfo(const std::string& path) {
  cv::VideoCapture cap(path);
  if (!cap.isOpened()) throw std::runtime_error("cannot open the video " + path);
  VideoInfo v;
  cv::Mat frame;
  while (cap.read(frame)) {
    if (v.frames == 0) {
      v.width = frame.cols;
      v.height = frame.rows;
    }
    ++v.frames;
  }
  return v;
}

RenderOutputs RenderNetwork(const Scene& sc, const RenderOptions& opt) {
  namespace fs = std::filesystem;
  RenderOutputs out;
  const fs::path dir(opt.out_dir);
  fs::create_directory(dir);
  const network::Route& route = *sc.route;
  const robot::Robot& robot = *sc.robot;
  const geometry::Bore& bore = *sc.bore;
  const kinematics::Timeline& tl = sc.timeline;
  cv::Ptr<cv::freetype::FreeType2> ft = cv::freetype::createFreeType2();
  ft->loadFontData("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", 0);
  const Mesh3 cut = BoreMesh(bore, true), solid = BoreMesh(bore, false);
  {
    // One OSMesa context at a time in the process (reports render networks from several threads).
    std::lock_guard<std::mutex> gl_lock(GlMutex());
    Gl gl(opt.width, opt.height);

    if (opt.overview) {
      auto [lo, hi] = route.Bounds();
      Vec3 center = 0.5 * (lo + hi);
      double radius = 0.5 * (hi - lo).norm();
      Camera cam{
          center + Vec3(1.0, -1.6, 0.9).normalized() * (radius / std::tan(units::Rad(20)) * 1.05),
          center, Vec3::UnitZ(), 40};
      std::vector<Mesh3> scene = {solid};
      for (auto& m : RobotMeshes(route, robot, sc.start, opt.mu_deg)) scene.push_back(m);
      cv::Mat img = gl.Render(scene, cam);
      Labels labels(img, *ft);
      labels.Reserve({0, 0, opt.width, 48});                    // the title
      labels.Reserve({0, opt.height - 44, opt.width / 2, 44});  // the scale bar
      // Where the robot stops at this roll, first: a red marker and its label.
      const cv::Scalar fail = Bgr(palette::VerdictColor("fail"));
      if (sc.stop) {
        const cv::Point p = gl.Project(sc.stop->center_W);
        cv::circle(img, p, 11, cv::Scalar(255, 255, 255), cv::FILLED, cv::LINE_AA);
        cv::circle(img, p, 8, fail, cv::FILLED, cv::LINE_AA);
        labels.Place(p, sc.stop_label + " (μ " + format::Fixed(opt.mu_deg, 0) + "°)", fail, 17,
                     true);
        labels.Reserve({p.x - 12, p.y - 12, 24, 24});
      }
      // The fittings that matter are named (every fitting but a straight pipe), the others
      // numbered; a label that would cover another is left out, so nothing piles up.
      std::vector<int> order;
      for (const auto& g : route.fittings()) order.push_back(g.index);
      std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
        auto rank = [&](int i) {
          return i == sc.stop_fitting                                                ? 0
                 : route.network().fittings[i].type() != network::FittingType::kPipe ? 1
                                                                                     : 2;
        };
        return rank(a) < rank(b);
      });
      for (int i : order) {
        const auto& g = route.fittings()[i];
        const cv::Point p = gl.Project(route.At(0.5 * (g.s0 + g.s1)).p);
        const network::Fitting& f = route.network().fittings[i];
        const bool named = f.type() != network::FittingType::kPipe || i == sc.stop_fitting;
        const bool ok = named && labels.Place(p, std::to_string(i) + " " + f.Describe(),
                                              cv::Scalar(60, 60, 60), 15, false);
        if (!ok && !labels.Place(p, std::to_string(i), cv::Scalar(90, 90, 90), 13, false)) continue;
        cv::circle(img, p, 3, cv::Scalar(0, 0, 0), cv::FILLED, cv::LINE_AA);
      }
      ft->putText(img, route.network().name, {20, 36}, 24, cv::Scalar(0, 0, 0), -1, cv::LINE_AA,
                  true);
      {
        auto [blo, bhi] = route.Bounds();
        DrawScaleBar(img, *ft, 0.5 * (bhi - blo).norm());
      }
      WritePng(img, dir / "overview.png");
      out.files.push_back("overview.png");
    }

    if (opt.frame_images || opt.video) {
      // One picture of the robot at a pose: the cut-open bore from behind, a caption, the legend.
      double total = 0;
      int drawn = 0;
      auto draw = [&](const mechanics::PoseState& st) {
        const double s = st.s;
        network::Pose pose = route.At(s);
        const Vec3 c = st.center_W;
        Camera cam{c + 750 * ViewDirection(pose.f.t), c, Vec3::UnitZ(), 40};
        if (std::abs(ViewDirection(pose.f.t).dot(Vec3::UnitZ())) > 0.95) cam.up = Vec3::UnitX();
        std::vector<Mesh3> scene = {cut};
        for (auto& m : RobotMeshes(route, robot, st, opt.mu_deg)) scene.push_back(m);
        auto t0 = std::chrono::steady_clock::now();
        cv::Mat img = gl.Render(scene, cam);
        total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
        ++drawn;
        const std::string caption =
            "t = " + format::Fixed((s - tl.start_s_mm) / tl.body_speed_mm_s, 1) +
            " s   s = " + format::Fixed(s, 1) + " mm   route[" + std::to_string(st.fitting) + "] " +
            route.network().fittings[st.fitting].Describe() +
            "   mu = " + format::Fixed(opt.mu_deg, 1) + " deg";
        cv::rectangle(img, {0, opt.height - 40}, {opt.width, opt.height}, cv::Scalar(255, 255, 255),
                      cv::FILLED);
        ft->putText(img, caption, {16, opt.height - 12}, std::clamp(opt.width / 64, 10, 22),
                    cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
        const char* names[3] = {"A", "B", "C"};
        for (int i = 0; i < 3; ++i) {
          auto rgb = TrackColor(i);
          cv::rectangle(img, {16 + 110 * i, 16}, {40 + 110 * i, 40},
                        cv::Scalar(rgb[2], rgb[1], rgb[0]), cv::FILLED);
          ft->putText(img, std::string("track ") + names[i], {46 + 110 * i, 35}, 16,
                      cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
        }
        return img;
      };
      if (opt.frame_images) {
        fs::create_directory(dir / "frames");
        PC_DEMAND(static_cast<int>(sc.frames.size()) == opt.frames, "a pose for every frame");
        for (int k = 0; k < opt.frames; ++k) {
          WritePng(draw(sc.frames[k]), dir / "frames" / ("frame_" + Num(k) + ".png"));
          out.files.push_back("frames/frame_" + Num(k) + ".png");
        }
      }
      if (opt.video) {
        const fs::path vid = dir / "traverse.webm";
        cv::VideoWriter video;
        OpenWebmQuietly(video, vid.string(), kVideoFps, cv::Size(opt.width, opt.height));
        if (!video.isOpened())
          throw OutputError("cannot open a VP8 WebM writer for " + vid.string());
        PC_DEMAND(static_cast<int>(sc.video_poses.size()) == sc.video.frames,
                  "a pose for every video frame");
        // Poses repeat once the robot has stopped (and in the last second): drawn once each.
        cv::Mat img;
        const mechanics::PoseState* prev = nullptr;
        for (const auto& st : sc.video_poses) {
          if (!prev || st.s != prev->s) img = draw(st);
          prev = &st;
          video.write(img);
        }
        video.release();
        std::error_code ec;
        if (fs::file_size(vid, ec) == 0 || ec) throw OutputError("cannot write " + vid.string());
        out.files.push_back("traverse.webm");
      }
      out.frame_seconds = total / std::max(1, drawn);
    }

  }  // OSMesa done

  if (opt.charts) WriteNetworkCharts(sc, opt, &out);
  return out;
}

std::array<uint8_t, 3> CoveredColor() { return {46, 160, 67}; }
std::array<uint8_t, 3> UncoveredColor() { return {214, 39, 40}; }
std::array<uint8_t, 3> LaunchColor() { return {40, 70, 230}; }

namespace {
std::array<float, 4> Rgba(const std::array<uint8_t, 3>& c) {
  return {c[0] / 255.f, c[1] / 255.f, c[2] / 255.f, 1};
}

// A tube of radius r along a -> b (open ends), 12 sides.
void AddTube(Mesh3& m, const Vec3& a, const Vec3& b, double r) {
  const Vec3 t = b - a;
  if (t.norm() < 1e-9) return;
  const Vec3 w = t.normalized();
  const Vec3 x = (std::abs(w.z()) < 0.9 ? Vec3::UnitZ() : Vec3::UnitX()).cross(w).normalized();
  const Vec3 y = w.cross(x);
  const int n = 12, base = static_cast<int>(m.v.size());
  for (int k = 0; k < n; ++k) {
    const double phi = 2 * M_PI * k / n;
    const Vec3 off = r * (std::cos(phi) * x + std::sin(phi) * y);
    m.v.push_back(a + off);
    m.v.push_back(b + off);
  }
  for (int k = 0; k < n; ++k) {
    const int k1 = (k + 1) % n;
    m.f.push_back({base + 2 * k, base + 2 * k1, base + 2 * k1 + 1});
    m.f.push_back({base + 2 * k, base + 2 * k1 + 1, base + 2 * k + 1});
  }
}
}  // namespace

void WriteSurveyOverview(const survey::Result& r, const std::string& path, int width, int height) {
  // The scene's extent: every centre line point.
  Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
  for (const auto& c : r.components)
    for (const auto& line : c.component.lines_mm)
      for (const Vec3& p : line) {
        lo = lo.cwiseMin(p);
        hi = hi.cwiseMax(p);
      }
  for (const auto& lp : r.launch_points) {
    lo = lo.cwiseMin(lp.end.point_mm);
    hi = hi.cwiseMax(lp.end.point_mm);
  }
  if (lo.x() > hi.x()) lo = hi = Vec3::Zero();
  const Vec3 center = 0.5 * (lo + hi);
  const double radius = std::max(0.5 * (hi - lo).norm(), 500.0);
  // A long line drawn at its true bore would be a hair: at least 0.4 % of the scene's size.
  const double thin = 0.004 * radius;
  Mesh3 covered, uncovered, launches, stops;
  covered.rgba = Rgba(CoveredColor());
  uncovered.rgba = Rgba(UncoveredColor());
  launches.rgba = Rgba(LaunchColor());
  stops.rgba = {0.1f, 0.1f, 0.1f, 1};
  for (const auto& c : r.components) {
    const double rad = std::max(0.5 * c.component.bore_mm, thin);
    for (const auto& line : c.component.lines_mm)
      for (size_t k = 1; k < line.size(); ++k)
        AddTube(c.covered ? covered : uncovered, line[k - 1], line[k], rad);
  }
  // Markers stand out of the tubes: wider than the widest bore drawn.
  double widest = thin;
  for (const auto& c : r.components) widest = std::max(widest, 0.5 * c.component.bore_mm);
  const double mark = std::max(2.5 * thin, 1.4 * widest);
  auto cube = [&](Mesh3& m, const Vec3& p, double h) {
    AddBox(m, p, h * Vec3::UnitX(), h * Vec3::UnitY(), h * Vec3::UnitZ());
  };
  for (const auto& lp : r.launch_points) cube(launches, lp.end.point_mm, mark);
  // Blocking spots: each route's stop at its farthest roll; routes stopping at one spot share
  // one label.
  struct Spot {
    Vec3 p;
    std::string text;
  };
  std::vector<Spot> spots;
  for (const auto& rt : r.routes) {
    const survey::Drive* d = survey::Farthest(rt);
    if (!d || d->complete || !d->first_failure) continue;
    const std::string what = "L" + std::to_string(rt.from + 1);
    auto same = std::find_if(spots.begin(), spots.end(),
                             [&](const Spot& s) { return (s.p - d->stop_mm).norm() < 2 * mark; });
    if (same != spots.end()) {
      same->text += ", " + what + " " + std::string(d->first_failure->name());
    } else {
      spots.push_back({d->stop_mm, what + " " + std::string(d->first_failure->name())});
      cube(stops, d->stop_mm, 1.4 * mark);
    }
  }

  namespace fs = std::filesystem;
  cv::Ptr<cv::freetype::FreeType2> ft = cv::freetype::createFreeType2();
  ft->loadFontData("/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", 0);
  cv::Mat img;
  Camera cam{
      center + Vec3(1.0, -1.6, 0.9).normalized() * (radius / std::tan(units::Rad(20)) * 1.05),
      center, Vec3::UnitZ(), 40};
  std::vector<cv::Point> launch_px, spot_px;
  {
    std::lock_guard<std::mutex> gl_lock(GlMutex());
    Gl gl(width, height);
    img = gl.Render({covered, uncovered, launches, stops}, cam);
    for (const auto& lp : r.launch_points) launch_px.push_back(gl.Project(lp.end.point_mm));
    for (const auto& sp : spots) spot_px.push_back(gl.Project(sp.p));
  }
  // Labels beside their point; one that would cover another moves up or down, with a leader.
  Labels labels(img, *ft);
  auto label = [&](const cv::Point& p, const std::string& text, const cv::Scalar& color) {
    labels.Place(p, text, color, 15, true);
  };
  for (size_t i = 0; i < launch_px.size(); ++i)
    label(launch_px[i], "L" + std::to_string(i + 1), Bgr(LaunchColor()));
  for (size_t i = 0; i < spot_px.size(); ++i)
    label(spot_px[i], "stop: " + spots[i].text, cv::Scalar(20, 20, 20));
  // Title and legend.
  std::string files;
  for (const auto& f : r.files)
    files += (files.empty() ? "" : ", ") + fs::path(f).filename().string();
  const double pct = r.total_length_mm > 0 ? 100 * r.covered_length_mm / r.total_length_mm : 0;
  ft->putText(img,
              "Survey of " + files + ": " + format::Fixed(pct, 1) + " % of " +
                  format::Fixed(r.total_length_mm / 1000, 1) + " m inspected there and back",
              {20, 34}, 22, cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
  const std::pair<std::array<uint8_t, 3>, std::string> keys[] = {
      {CoveredColor(), "inspected there and back"},
      {UncoveredColor(), "not inspected"},
      {LaunchColor(), "launch point (open end)"},
      {{26, 26, 26}, "where a route stops (its farthest roll)"}};
  int y = 56;
  for (const auto& [rgb, text] : keys) {
    cv::rectangle(img, {20, y}, {38, y + 18}, Bgr(rgb), cv::FILLED);
    ft->putText(img, text, {46, y + 15}, 15, cv::Scalar(0, 0, 0), -1, cv::LINE_AA, true);
    y += 26;
  }
  DrawScaleBar(img, *ft, radius);
  WritePng(img, path);
}

}  // namespace pipeclimb::render
