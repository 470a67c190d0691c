#include "maxinfo/deep/render/video_writer.hpp"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

extern char** environ;

namespace maxinfo::deep {
namespace fs = std::filesystem;
namespace {

std::uint32_t crc32(const std::string& bytes, std::size_t from) {
  static const std::array<std::uint32_t, 256> table = [] {
    std::array<std::uint32_t, 256> t{};
    for (std::uint32_t n = 0; n < 256; ++n) {
      std::uint32_t c = n;
      for (int k = 0; k < 8; ++k) c = (c & 1U) != 0 ? 0xEDB88320U ^ (c >> 1) : c >> 1;
      t[n] = c;
    }
    return t;
  }();
  std::uint32_t c = 0xFFFFFFFFU;
  for (std::size_t i = from; i < bytes.size(); ++i)
    c = table[(c ^ static_cast<std::uint8_t>(bytes[i])) & 0xFFU] ^ (c >> 8);
  return c ^ 0xFFFFFFFFU;
}

void put32(std::string& s, std::uint32_t v) {
  for (int shift = 24; shift >= 0; shift -= 8) s += static_cast<char>((v >> shift) & 0xFFU);
}

// Appends a PNG chunk: length, type, data, CRC of type and data.
void chunk(std::string& png, const char* type, const std::string& data) {
  put32(png, static_cast<std::uint32_t>(data.size()));
  const std::size_t start = png.size();
  png += type;
  png += data;
  put32(png, crc32(png, start));
}

std::string read_tail(const fs::path& file, std::size_t max) {
  std::ifstream in(file);
  std::stringstream s;
  s << in.rdbuf();
  std::string text = s.str();
  while (!text.empty() && (text.back() == '\n' || text.back() == '\r')) text.pop_back();
  return text.size() > max ? "..." + text.substr(text.size() - max) : text;
}

// Writes all of n bytes to fd; false when the reader has gone (EPIPE). SIGPIPE is blocked for
// the write and a pending one discarded, so a dead ffmpeg is an error here, not a process kill.
bool write_all(int fd, const std::uint8_t* data, std::size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  bool ok = true;
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      ok = false;
      break;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
  if (!ok) {
    const timespec zero{0, 0};
    sigtimedwait(&pipe_set, nullptr, &zero);
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return ok;
}

}  // namespace

std::string find_ffmpeg() {
  if (const char* forced = std::getenv("MAXINFO_FFMPEG")) return forced;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path != nullptr ? path : "/usr/bin:/bin");
  for (std::string dir; std::getline(dirs, dir, ':');) {
    const fs::path candidate = fs::path(dir.empty() ? "." : dir) / "ffmpeg";
    if (::access(candidate.c_str(), X_OK) == 0) return candidate.string();
  }
  return "";
}

std::string encode_png(const Frame& f) {
  std::string png = "\x89PNG\r\n\x1a\n";
  std::string ihdr;
  put32(ihdr, static_cast<std::uint32_t>(f.width));
  put32(ihdr, static_cast<std::uint32_t>(f.height));
  ihdr += std::string("\x08\x02\x00\x00\x00", 5);  // 8 bits, RGB, deflate, no filter, no interlace
  chunk(png, "IHDR", ihdr);
  // the scanlines, each after filter byte 0, in a zlib stream of stored blocks
  std::string raw;
  const std::size_t row = 3 * static_cast<std::size_t>(f.width);
  for (int y = 0; y < f.height; ++y) {
    raw += '\0';
    raw.append(reinterpret_cast<const char*>(f.rgb.data()) + static_cast<std::size_t>(y) * row,
               row);
  }
  std::string z = "\x78\x01";
  for (std::size_t at = 0; at < raw.size() || at == 0;) {
    const std::size_t len = std::min<std::size_t>(65535, raw.size() - at);
    const bool last = at + len == raw.size();
    z += static_cast<char>(last ? 1 : 0);
    z += static_cast<char>(len & 0xFFU);
    z += static_cast<char>((len >> 8) & 0xFFU);
    z += static_cast<char>(~len & 0xFFU);
    z += static_cast<char>((~len >> 8) & 0xFFU);
    z.append(raw, at, len);
    at += len;
    if (last) break;
  }
  std::uint32_t a = 1, b = 0;  // Adler-32 of the uncompressed data
  for (unsigned char c : raw) {
    a = (a + c) % 65521U;
    b = (b + a) % 65521U;
  }
  put32(z, (b << 16) | a);
  chunk(png, "IDAT", z);
  chunk(png, "IEND", "");
  return png;
}

VideoWriter::VideoWriter(fs::path stem, int width, int height, double fps, std::string ffmpeg)
    : stem_(std::move(stem)),
      width_(width),
      height_(height),
      format_(ffmpeg.empty() ? VideoFormat::png_frames : VideoFormat::mp4) {
  const std::string pid = std::to_string(::getpid());
  if (format_ == VideoFormat::png_frames) {
    temporary_ = stem_.string() + ".frames.tmp-" + pid;
    fs::remove_all(temporary_);
    fs::create_directories(temporary_);
    return;
  }
  if (width % 2 != 0 || height % 2 != 0)
    throw Error("a video of " + std::to_string(width) + "x" + std::to_string(height) +
                ": an MP4's width and height must be even (H.264's 4:2:0 sampling)");
  temporary_ = stem_.string() + ".mp4.tmp-" + pid;
  const std::string log = temporary_.string() + ".log";
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw Error("cannot make a pipe to ffmpeg: " + std::string(std::strerror(errno)));
  char rate[32];
  std::snprintf(rate, sizeof rate, "%.6g", fps);
  const std::string size = std::to_string(width) + "x" + std::to_string(height);
  std::vector<std::string> args = {ffmpeg,
                                   "-hide_banner",
                                   "-loglevel",
                                   "error",
                                   "-y",
                                   "-f",
                                   "rawvideo",
                                   "-pix_fmt",
                                   "rgb24",
                                   "-s",
                                   size,
                                   "-r",
                                   rate,
                                   "-i",
                                   "-",
                                   "-an",
                                   "-c:v",
                                   "libx264",
                                   "-preset",
                                   "veryfast",
                                   "-crf",
                                   "18",
                                   "-pix_fmt",
                                   "yuv420p",
                                   "-threads",
                                   "1",
                                   "-f",
                                   "mp4",
                                   temporary_.string()};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, fds[0], 0);
  posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, 1, 2);
  const int rc = posix_spawn(&child_, ffmpeg.c_str(), &actions, nullptr, argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  ::close(fds[0]);
  if (rc != 0) {
    ::close(fds[1]);
    child_ = -1;
    throw Error("cannot start ffmpeg (" + ffmpeg + "): " + std::strerror(rc));
  }
  pipe_ = fds[1];
}

VideoWriter::~VideoWriter() {
  if (finished_) return;
  if (pipe_ >= 0) ::close(pipe_);
  if (child_ > 0) {
    ::kill(child_, SIGTERM);
    int status = 0;
    ::waitpid(child_, &status, 0);
  }
  std::error_code ec;
  fs::remove_all(temporary_, ec);
  fs::remove(temporary_.string() + ".log", ec);
}

void VideoWriter::add(const Frame& f) {
  if (f.width != width_ || f.height != height_ ||
      f.rgb.size() != 3 * static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_))
    throw Error("VideoWriter: a frame of " + std::to_string(f.width) + "x" +
                std::to_string(f.height) + " in a video of " + std::to_string(width_) + "x" +
                std::to_string(height_));
  if (format_ == VideoFormat::png_frames) {
    char name[32];
    std::snprintf(name, sizeof name, "frame-%05lld.png", static_cast<long long>(frames_));
    std::ofstream out(temporary_ / name, std::ios::binary);
    out << encode_png(f);
    if (!out) throw Error("cannot write " + (temporary_ / name).string());
  } else if (!write_all(pipe_, f.rgb.data(), f.rgb.size())) {
    throw Error("ffmpeg stopped while encoding " + stem_.string() +
                ".mp4: " + read_tail(temporary_.string() + ".log", 600));
  }
  ++frames_;
}

fs::path VideoWriter::finish() {
  fs::path target;
  if (format_ == VideoFormat::mp4) {
    ::close(pipe_);
    pipe_ = -1;
    int status = 0;
    while (::waitpid(child_, &status, 0) < 0 && errno == EINTR) {
    }
    child_ = -1;
    const std::string log = temporary_.string() + ".log";
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
      throw Error("ffmpeg failed to encode " + stem_.string() + ".mp4 (exit status " +
                  std::to_string(WIFEXITED(status) ? WEXITSTATUS(status) : -1) +
                  "): " + read_tail(log, 600));
    std::error_code ec;
    fs::remove(log, ec);
    target = stem_.string() + ".mp4";
  } else {
    target = stem_;
    fs::remove_all(target);
  }
  fs::rename(temporary_, target);
  finished_ = true;
  return target;
}

}  // namespace maxinfo::deep
