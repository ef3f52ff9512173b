#include "lola/unix_socket.h"

#include <fcntl.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/stat.h>
#include <sys/un.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

namespace lipmwalk::lola {
namespace {

using Clock = std::chrono::steady_clock;

// Retry period of ConnectUnix while the server is not there yet [s].
constexpr double kConnectRetry = 0.01;

Clock::time_point Deadline(double timeout_s) {
  const double t = std::isfinite(timeout_s) ? std::max(0.0, timeout_s) : 1e6;
  return Clock::now() +
         std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(t));
}

// Milliseconds until the deadline for poll(), rounded up so that a wait never ends early.
int MsLeft(Clock::time_point deadline) {
  const auto left = deadline - Clock::now();
  if (left <= Clock::duration::zero()) return 0;
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(left).count();
  return static_cast<int>(std::min<long long>((us + 999) / 1000, 1 << 30));
}

void SetErr(int* err, int value) {
  if (err != nullptr) *err = value;
}

bool SetNonBlocking(int fd) {
  const int flags = fcntl(fd, F_GETFL, 0);
  return flags >= 0 && fcntl(fd, F_SETFL, flags | O_NONBLOCK) == 0;
}

bool MakeAddress(const std::string& path, sockaddr_un* addr) {
  std::memset(addr, 0, sizeof *addr);
  addr->sun_family = AF_UNIX;
  if (path.empty() || path.size() >= sizeof addr->sun_path) return false;
  std::memcpy(addr->sun_path, path.c_str(), path.size() + 1);
  return true;
}

// Waits for `events` on fd until the deadline: 1 ready, 0 timeout, -1 error (errno set).
int WaitFor(int fd, short events, Clock::time_point deadline) {
  for (;;) {
    pollfd p{fd, events, 0};
    const int n = poll(&p, 1, MsLeft(deadline));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return n;
    return 1;  // readable/writable, or an error/hang-up that the next read/write reports
  }
}

IoStatus FromErrno(int e) {
  if (e == EPIPE || e == ECONNRESET || e == ENOTCONN || e == EBADF) return IoStatus::kClosed;
  return IoStatus::kError;
}

// After a read or write that moved nothing and set errno `e`: kOk when it may be tried again
// (interrupted, or the socket became ready before the deadline), else the status to return.
IoStatus AwaitRetry(int fd, short events, int e, Clock::time_point deadline, int* err) {
  if (e == EINTR) return IoStatus::kOk;
  if (e != EAGAIN && e != EWOULDBLOCK) {
    SetErr(err, e);
    return FromErrno(e);
  }
  const int ready = WaitFor(fd, events, deadline);
  if (ready < 0) {
    SetErr(err, errno);
    return IoStatus::kError;
  }
  return ready == 0 ? IoStatus::kTimeout : IoStatus::kOk;
}

}  // namespace

const char* IoStatusName(IoStatus status) {
  switch (status) {
    case IoStatus::kOk:
      return "ok";
    case IoStatus::kTimeout:
      return "timeout";
    case IoStatus::kClosed:
      return "closed";
    case IoStatus::kError:
      return "error";
  }
  return "?";
}

UnixSocket& UnixSocket::operator=(UnixSocket&& other) noexcept {
  if (this != &other) {
    Close();
    fd_ = other.fd_;
    other.fd_ = -1;
  }
  return *this;
}

void UnixSocket::Close() {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
}

IoStatus ConnectUnix(const std::string& path, double timeout_s, UnixSocket* out, int* err) {
  sockaddr_un addr;
  if (!MakeAddress(path, &addr)) {
    SetErr(err, ENAMETOOLONG);
    return IoStatus::kError;
  }
  const Clock::time_point deadline = Deadline(timeout_s);
  for (;;) {
    UnixSocket s(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
    if (!s.valid()) {
      SetErr(err, errno);
      return IoStatus::kError;
    }
    // connect blocking (a local connect completes at once or fails), then switch to non-blocking
    if (::connect(s.fd(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) == 0) {
      if (!SetNonBlocking(s.fd())) {
        SetErr(err, errno);
        return IoStatus::kError;
      }
      *out = std::move(s);
      return IoStatus::kOk;
    }
    const int e = errno;
    SetErr(err, e);
    if (e != ENOENT && e != ECONNREFUSED && e != EAGAIN && e != EINTR) return IoStatus::kError;
    if (Clock::now() >= deadline) return IoStatus::kTimeout;
    std::this_thread::sleep_for(std::chrono::duration<double>(kConnectRetry));
  }
}

IoStatus ListenUnix(const std::string& path, UnixSocket* out, int* err) {
  sockaddr_un addr;
  if (!MakeAddress(path, &addr)) {
    SetErr(err, ENAMETOOLONG);
    return IoStatus::kError;
  }
  // a socket file left by an earlier run would make bind fail; remove it (only a socket)
  struct stat st;
  if (::lstat(path.c_str(), &st) == 0 && S_ISSOCK(st.st_mode)) ::unlink(path.c_str());
  UnixSocket s(::socket(AF_UNIX, SOCK_STREAM | SOCK_CLOEXEC, 0));
  if (!s.valid() || ::bind(s.fd(), reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 ||
      ::listen(s.fd(), 1) != 0 || !SetNonBlocking(s.fd())) {
    SetErr(err, errno);
    return IoStatus::kError;
  }
  *out = std::move(s);
  return IoStatus::kOk;
}

IoStatus AcceptUnix(const UnixSocket& listener, double timeout_s, UnixSocket* out, int* err) {
  const Clock::time_point deadline = Deadline(timeout_s);
  for (;;) {
    const int fd = ::accept4(listener.fd(), nullptr, nullptr, SOCK_CLOEXEC | SOCK_NONBLOCK);
    if (fd >= 0) {
      *out = UnixSocket(fd);
      return IoStatus::kOk;
    }
    const int e = errno;
    if (e != EAGAIN && e != EWOULDBLOCK && e != EINTR && e != ECONNABORTED) {
      SetErr(err, e);
      return IoStatus::kError;
    }
    const int ready = WaitFor(listener.fd(), POLLIN, deadline);
    if (ready < 0) {
      SetErr(err, errno);
      return IoStatus::kError;
    }
    if (ready == 0) return IoStatus::kTimeout;
  }
}

IoStatus ReadFully(int fd, std::uint8_t* buffer, std::size_t size, std::size_t* filled,
                   double timeout_s, int* err) {
  if (fd < 0) return IoStatus::kClosed;
  const Clock::time_point deadline = Deadline(timeout_s);
  while (*filled < size) {
    const ssize_t n = ::recv(fd, buffer + *filled, size - *filled, 0);
    if (n > 0) {
      *filled += static_cast<std::size_t>(n);
      continue;
    }
    if (n == 0) return IoStatus::kClosed;  // EOF
    const IoStatus s = AwaitRetry(fd, POLLIN, errno, deadline, err);
    if (s != IoStatus::kOk) return s;
  }
  return IoStatus::kOk;
}

IoStatus ReadSome(int fd, std::uint8_t* buffer, std::size_t size, std::size_t* got,
                  double timeout_s, int* err) {
  *got = 0;
  if (fd < 0) return IoStatus::kClosed;
  const Clock::time_point deadline = Deadline(timeout_s);
  for (;;) {
    const ssize_t n = ::recv(fd, buffer, size, 0);
    if (n > 0) {
      *got = static_cast<std::size_t>(n);
      return IoStatus::kOk;
    }
    if (n == 0) return IoStatus::kClosed;
    const IoStatus s = AwaitRetry(fd, POLLIN, errno, deadline, err);
    if (s != IoStatus::kOk) return s;
  }
}

IoStatus WriteFully(int fd, const std::uint8_t* data, std::size_t size, std::size_t* written,
                    double timeout_s, int* err) {
  if (fd < 0) return IoStatus::kClosed;
  const Clock::time_point deadline = Deadline(timeout_s);
  while (*written < size) {
    const ssize_t n = ::send(fd, data + *written, size - *written, MSG_NOSIGNAL);
    if (n > 0) {
      *written += static_cast<std::size_t>(n);
      continue;
    }
    const IoStatus s = AwaitRetry(fd, POLLOUT, n < 0 ? errno : EAGAIN, deadline, err);
    if (s != IoStatus::kOk) return s;
  }
  return IoStatus::kOk;
}

}  // namespace lipmwalk::lola
