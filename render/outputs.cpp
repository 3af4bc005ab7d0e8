// Writing the drawings: option checks, output checks before any drawing, atomic files, and the
// ffmpeg pipe for videos.
#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <future>
#include <memory>
#include <sstream>

#include "render/drawings.hpp"
#include "render/rasterizer.hpp"
#include "scenes/foundation/file_io.hpp"

extern char** environ;

namespace multinav::render {
namespace {

/// Path plots render at twice the size (on top of 4x multisampling): thin footprint rings and
/// small text come out visibly smoother, and the cost stays well inside the time budget.
constexpr int kPlotSupersample = 1;

std::string number_text(double v) {
  std::ostringstream s;
  s.imbue(std::locale::classic());
  s << v;
  return s.str();
}

/// Writes all of `data` to a pipe without letting SIGPIPE kill the process when the reader
/// (ffmpeg) has died: SIGPIPE is blocked for this thread while writing and any pending one is
/// consumed afterwards, which leaves the process's signal dispositions untouched.
bool write_pipe(int fd, const std::uint8_t* data, std::size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool ok = true;
  std::size_t done = 0;
  while (done < n) {
    const ssize_t w = ::write(fd, data + done, n - done);
    if (w < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    done += static_cast<std::size_t>(w);
  }
  if (!ok && errno == EPIPE) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

/// An ffmpeg process reading raw RGB frames on its standard input and writing a temporary file
/// next to the target, renamed over it only when ffmpeg succeeds.
class VideoPipe {
 public:
  VideoPipe(const std::string& ffmpeg, const std::string& path, int size, double fps)
      : path_(path) {
    const std::filesystem::path p(path);
    // Keep the extension last: ffmpeg picks the container from it.
    std::string name = ".";
    name += p.stem().string();
    name += ".tmp." + std::to_string(::getpid());
    name += p.extension().string();
    tmp_ = (p.parent_path() / name).string();
    const std::string dims = std::to_string(size) + "x" + std::to_string(size);
    const std::string rate = number_text(fps);
    std::vector<std::string> args = {ffmpeg, "-hide_banner", "-loglevel", "error", "-y",
                                     "-f",   "rawvideo",     "-pix_fmt",  "rgb24", "-s",
                                     dims,   "-r",           rate,        "-i",    "-",
                                     "-an",  "-pix_fmt",     "yuv420p"};
    // MP4 and QuickTime: the index goes first, so a browser plays the video while it loads.
    const std::string ext = lower_extension(path);
    if (ext == ".mp4" || ext == ".m4v" || ext == ".mov") {
      args.insert(args.end(), {"-movflags", "+faststart"});
    }
    args.push_back(tmp_);
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    argv.push_back(nullptr);
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) {
      throw std::runtime_error(std::string("cannot create a pipe: ") + std::strerror(errno));
    }
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_adddup2(&actions, fds[0], STDIN_FILENO);
    const int rc = posix_spawn(&pid_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
    posix_spawn_file_actions_destroy(&actions);
    ::close(fds[0]);
    if (rc != 0) {
      ::close(fds[1]);
      throw std::runtime_error("cannot start " + ffmpeg + ": " + std::strerror(rc));
    }
    fd_ = fds[1];
  }

  ~VideoPipe() {
    if (fd_ >= 0) ::close(fd_);
    if (pid_ > 0) {
      int status = 0;
      ::waitpid(pid_, &status, 0);
      ::unlink(tmp_.c_str());
    }
  }

  VideoPipe(const VideoPipe&) = delete;
  VideoPipe& operator=(const VideoPipe&) = delete;

  void frame(const Image& img) {
    if (!write_pipe(fd_, img.rgb.data(), img.rgb.size())) {
      finish();  // throws with ffmpeg's status
      throw std::runtime_error("ffmpeg stopped reading frames");
    }
  }

  void finish() {
    ::close(fd_);
    fd_ = -1;
    int status = 0;
    while (::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) {
      ::unlink(tmp_.c_str());
      throw std::runtime_error(path_ + ": ffmpeg failed (" +
                               (WIFEXITED(status)
                                    ? "exit status " + std::to_string(WEXITSTATUS(status))
                                    : std::string("killed")) +
                               "); its messages are above");
    }
    if (::rename(tmp_.c_str(), path_.c_str()) != 0) {
      const std::string why = std::strerror(errno);
      ::unlink(tmp_.c_str());
      throw FileError(path_ + ": cannot replace: " + why);
    }
  }

 private:
  std::string path_, tmp_;
  pid_t pid_ = -1;
  int fd_ = -1;
};

}  // namespace

void check_size(int size) {
  if (size < kMinSize || size > kMaxSize) {
    throw RenderError("image size " + std::to_string(size) + " is out of range [" +
                      std::to_string(kMinSize) + ", " + std::to_string(kMaxSize) + "] px");
  }
}

void check_fps(double fps) {
  if (!std::isfinite(fps) || fps <= 0.0 || fps > kMaxFps) {
    throw RenderError("fps " + number_text(fps) + " is out of range (0, " + number_text(kMaxFps) +
                      "] frames per simulated second");
  }
}

void write_path_plot(const ReportView& report, const PlotOptions& options, const PlotOutputs& out) {
  const FigureSize fig = resolve_figure(options);
  check_robot_subset(report, options);
  if (out.png.empty() && out.svg.empty() && out.pdf.empty()) {
    throw RenderError("path plot: no output file given");
  }
  for (const std::string* p : {&out.png, &out.svg, &out.pdf}) {
    if (!p->empty()) check_writable(*p);
  }
  const Font font(options.font_path);
  const DisplayList dl = build_path_plot(report, options, font);
  // Every file is made in memory first, then each is written atomically.
  std::string png, svg, pdf;
  if (!out.png.empty()) {
    Rasterizer raster;
    png = encode_png(raster.draw(dl, font, kPlotSupersample));
  }
  if (!out.svg.empty()) svg = to_svg(dl, fig.px_per_pt());
  if (!out.pdf.empty()) pdf = to_pdf(dl, fig.px_per_pt(), font);
  if (!out.png.empty()) write_file_atomic(out.png, png);
  if (!out.svg.empty()) write_file_atomic(out.svg, svg);
  if (!out.pdf.empty()) write_file_atomic(out.pdf, pdf);
}

void write_path_plot(const ReportView& report, const PlotOptions& options,
                     const std::string& png_path, const std::string& svg_path) {
  PlotOutputs out;
  out.png = png_path;
  out.svg = svg_path;
  write_path_plot(report, options, out);
}

std::string lower_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return ext;
}

void check_extension(std::string_view option, const std::string& path,
                     std::span<const std::string_view> extensions) {
  const std::string ext = lower_extension(path);
  for (const std::string_view allowed : extensions) {
    if (ext == allowed) return;
  }
  std::string supported;
  for (const std::string_view allowed : extensions) {
    supported += (supported.empty() ? "" : ", ") + std::string(allowed);
  }
  throw RenderError(
      std::string(option) + " " + path + ": " +
      (ext.empty() ? std::string("no file extension") : "unsupported format \"" + ext + "\"") +
      " (supported: " + supported + ")");
}

PlotOutputs plot_outputs(const std::string& plot, const std::string& svg, const std::string& pdf) {
  static constexpr std::array<std::string_view, 1> kSvg{".svg"}, kPdf{".pdf"};
  PlotOutputs out;
  if (!plot.empty()) {
    check_extension("--plot", plot, kPlotExtensions);
    const std::string ext = lower_extension(plot);
    (ext == ".pdf" ? out.pdf : ext == ".svg" ? out.svg : out.png) = plot;
  }
  if (!svg.empty()) {
    check_extension("--svg", svg, kSvg);
    if (!out.svg.empty()) throw RenderError("two SVG outputs (--plot " + plot + " and --svg)");
    out.svg = svg;
  }
  if (!pdf.empty()) {
    check_extension("--pdf", pdf, kPdf);
    if (!out.pdf.empty()) throw RenderError("two PDF outputs (--plot " + plot + " and --pdf)");
    out.pdf = pdf;
  }
  return out;
}

bool check_frame_folder(const std::string& frames_dir) {
  std::error_code ec;
  if (std::filesystem::is_directory(frames_dir, ec)) {
    check_writable(frame_path(frames_dir, 0, 1));
    return false;
  }
  if (std::filesystem::exists(frames_dir, ec)) {
    throw FileError(frames_dir + ": exists and is not a folder");
  }
  std::string dir = frames_dir;  // "frames/" names the folder "frames"
  while (dir.size() > 1 && dir.back() == '/') dir.pop_back();
  check_writable(dir);  // its parent exists and is writable
  return true;
}

long frame_count(const ReportView& report, double fps) {
  check_fps(fps);
  const double n = std::floor(report.end_time_s * fps + 1e-9) + 1.0;
  return n > static_cast<double>(kMaxFrames) ? kMaxFrames + 1 : static_cast<long>(n);
}

std::string frame_path(const std::string& frames_dir, long index, long count) {
  const int digits = std::max(5, static_cast<int>(std::to_string(std::max(0L, count - 1)).size()));
  std::string num = std::to_string(index);
  if (static_cast<int>(num.size()) < digits) {
    num.insert(0, static_cast<std::size_t>(digits) - num.size(), '0');
  }
  return (std::filesystem::path(frames_dir) / (kFrameNamePrefix + num + kFrameNameSuffix)).string();
}

std::string find_program(const std::string& program) {
  if (program.empty()) return {};
  auto runnable = [](const std::string& p) {
    struct stat st {};
    return ::stat(p.c_str(), &st) == 0 && S_ISREG(st.st_mode) && ::access(p.c_str(), X_OK) == 0;
  };
  if (program.find('/') != std::string::npos) return runnable(program) ? program : std::string();
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "");
  std::string dir;
  while (std::getline(dirs, dir, ':')) {
    const std::string candidate = (dir.empty() ? std::string(".") : dir) + "/" + program;
    if (runnable(candidate)) return candidate;
  }
  return {};
}

long write_frames(const ReportView& report, const FrameOptions& options,
                  const std::string& frames_dir, const std::string& video_path) {
  // Every check before the first frame is drawn, so a bad request leaves nothing behind.
  check_size(options.size);
  check_fps(options.fps);
  if (frames_dir.empty() && video_path.empty()) throw RenderError("frames: no output given");
  std::string ffmpeg;
  if (!video_path.empty()) {
    check_extension("--video", video_path, kVideoExtensions);
    ffmpeg = find_program(options.ffmpeg);
    if (ffmpeg.empty()) {
      throw RenderError(
          "video output needs ffmpeg, which is not installed (install it with "
          "`apt-get install ffmpeg`, or write PNG frames with --frames instead)");
    }
    if (options.size % 2 != 0) {
      throw RenderError("video output needs an even image size (yuv420p), got " +
                        std::to_string(options.size));
    }
    check_writable(video_path);
  }
  const long count = frame_count(report, options.fps);
  if (count > kMaxFrames) {
    throw RenderError(report.source + ": " + number_text(report.end_time_s) + " s at " +
                      number_text(options.fps) + " fps would make more than " +
                      std::to_string(kMaxFrames) + " frames; lower --fps");
  }
  const bool create_dir = !frames_dir.empty() && check_frame_folder(frames_dir);
  const Font font(options.font_path);
  if (create_dir) {
    std::error_code ec;
    std::filesystem::create_directory(frames_dir, ec);
    if (ec) throw FileError(frames_dir + ": cannot create the frame folder: " + ec.message());
  }
  Rasterizer raster;  // one GL context and glyph atlas for all frames
  std::unique_ptr<VideoPipe> video;
  if (!video_path.empty())
    video = std::make_unique<VideoPipe>(ffmpeg, video_path, options.size, options.fps);
  const double window = contact_window(options.fps);
  // PNG encoding takes longer than drawing a frame: encode frame k on a second thread while
  // frame k + 1 is drawn (one frame in flight, so memory stays bounded and errors surface at once).
  std::future<void> pending;
  for (long k = 0; k < count; ++k) {
    const double t = static_cast<double>(k) / options.fps;
    auto img = std::make_shared<const Image>(
        raster.draw(build_frame(report, options.size, font, t, window), font));
    if (video) video->frame(*img);
    if (pending.valid()) pending.get();
    if (!frames_dir.empty()) {
      pending = std::async(std::launch::async, [img, path = frame_path(frames_dir, k, count)] {
        write_file_atomic(path, encode_png(*img));
      });
    }
    if (options.progress) options.progress(k + 1, count);
  }
  if (pending.valid()) pending.get();
  if (video) video->finish();
  return count;
}

}  // namespace multinav::render
