// Offscreen rendering of a run to MP4, headless.
//
// Rendering: an EGL context on Mesa's surfaceless platform (eglGetPlatformDisplayEXT with
// EGL_PLATFORM_SURFACELESS_MESA; no X server, no GPU needed: llvmpipe), made current before
// mjr_makeContext, drawing into MuJoCo's offscreen buffer. Encoding: raw RGB frames piped through
// popen into `ffmpeg -f rawvideo ... -vf vflip -c:v libx264 -pix_fmt yuv420p FILE.mp4`.
// Debian packages: libegl-dev libegl-mesa0 libgl1-mesa-dri (EGL + llvmpipe) and ffmpeg, all in
// scripts/install-deps. A 640x480 frame costs about 25-30 ms on llvmpipe on an idle 2-core machine
// (measured with MuJoCo 2.2.2 on Debian 12), more with other load: the runner renders only at
// the video's frame rate.
#pragma once

#include <mujoco/mujoco.h>

#include <Eigen/Core>
#include <cstdio>
#include <string>
#include <vector>

namespace lipmwalk::sim {

struct VideoOptions {
  int width = 640;           ///< [px], at most the model's offscreen buffer (ModelOptions)
  int height = 480;          ///< [px]
  double fps = 30.0;         ///< frames per second of simulated time
  double distance = 1.3;     ///< camera distance from the tracked point [m]
  double azimuth = 135.0;    ///< [deg]: 135 looks from the robot's front right (side-front)
  double elevation = -15.0;  ///< [deg]
};

/// Renders frames of a MuJoCo model and encodes them into an MP4 file.
class VideoRecorder {
 public:
  /// Opens the EGL context, MuJoCo's render context and the ffmpeg pipe.
  /// @throws std::runtime_error if EGL, the GL context or ffmpeg cannot be started
  VideoRecorder(const mjModel* m, const std::string& path, const VideoOptions& options);
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  /// Renders the state `d` with the camera looking at `lookat` (world, [m]) and a time label,
  /// and sends the frame to ffmpeg. @throws std::runtime_error if ffmpeg stopped.
  void AddFrame(const mjData* d, const Eigen::Vector3d& lookat);

  /// Finishes the file. @throws std::runtime_error if ffmpeg reports a failure.
  void Close();

  int frames() const { return frames_; }

 private:
  void ReleaseGl();

  const mjModel* m_;
  VideoOptions options_;
  std::string path_;
  void* display_ = nullptr;  // EGLDisplay
  void* context_ = nullptr;  // EGLContext
  bool gl_ready_ = false;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption vopt_;
  mjrContext rcontext_;
  std::vector<unsigned char> rgb_;
  FILE* ffmpeg_ = nullptr;
  int frames_ = 0;
};

}  // namespace lipmwalk::sim
