#include "gate.h"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/resource.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <condition_variable>
#include <cstring>
#include <deque>
#include <exception>
#include <list>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "socnav/core/error.h"

namespace socnav::view::detail {
namespace {

using Clock = std::chrono::steady_clock;

int milliseconds_until(Clock::time_point t) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(t - Clock::now()).count();
  return int(std::max<long long>(0, std::min<long long>(left, 1000)));
}

/// Waits until `fd` is ready for `events`, or gives up when `deadline` passes or the gate stops.
bool wait_for(int fd, short events, Clock::time_point deadline, const std::atomic<bool>& stopping) {
  while (!stopping) {
    pollfd p{fd, events, 0};
    const int n = ::poll(&p, 1, std::min(milliseconds_until(deadline), 100));
    if (n > 0) return true;
    if (n < 0 && errno != EINTR) return false;
    if (Clock::now() >= deadline) return false;
  }
  return false;
}

void address_of(int fd, bool peer, std::string& ip, int& port) {
  sockaddr_storage a{};
  socklen_t size = sizeof a;
  if ((peer ? ::getpeername(fd, reinterpret_cast<sockaddr*>(&a), &size)
            : ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &size)) != 0) {
    return;
  }
  char host[NI_MAXHOST], service[NI_MAXSERV];
  if (::getnameinfo(reinterpret_cast<sockaddr*>(&a), size, host, sizeof host, service, sizeof service,
                    NI_NUMERICHOST | NI_NUMERICSERV) == 0) {
    ip = host;
    port = std::atoi(service);
  }
}

/// A short answer, written without waiting, before a refused connection is closed.
void refuse(int fd, const char* status_line, const char* why) {
  const std::string text = std::string("HTTP/1.1 ") + status_line + "\r\nContent-Type: text/plain\r\nContent-Length: " +
                           std::to_string(std::strlen(why)) + "\r\nConnection: close\r\n\r\n" + why;
  (void)!::send(fd, text.data(), text.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
  ::close(fd);
}

/// The most file descriptors the process may hold: 1,000 idle connections must not use up
/// a soft limit of 1,024.
void raise_descriptor_limit() {
  rlimit limit{};
  if (::getrlimit(RLIMIT_NOFILE, &limit) == 0 && limit.rlim_cur < limit.rlim_max) {
    limit.rlim_cur = std::min<rlim_t>(limit.rlim_max, 65536);
    ::setrlimit(RLIMIT_NOFILE, &limit);
  }
}

struct Waiting {
  int fd;
  Clock::time_point deadline;
  std::string head;
};

/// Complete heads waiting for a worker.
class ReadyQueue {
 public:
  void push(int fd, std::string head) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ready_.push_back({fd, {}, std::move(head)});
    }
    wake_.notify_one();
  }
  /// The next connection, or none once stopped.
  std::optional<Waiting> pop() {
    std::unique_lock<std::mutex> lock(mutex_);
    wake_.wait(lock, [&] { return stopped_ || !ready_.empty(); });
    if (ready_.empty()) return std::nullopt;
    Waiting w = std::move(ready_.front());
    ready_.pop_front();
    return w;
  }
  void stop() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopped_ = true;
      for (const Waiting& w : ready_) ::close(w.fd);
      ready_.clear();
    }
    wake_.notify_all();
  }

 private:
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Waiting> ready_;
  bool stopped_ = false;
};

/// Reads what `w`'s socket has; returns false when the connection is over (closed by the
/// client, refused as too long) and true while it waits for more.
bool read_some(Waiting& w, ReadyQueue& ready) {
  char buffer[4096];
  while (true) {
    const ssize_t n = ::recv(w.fd, buffer, sizeof buffer, MSG_DONTWAIT);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      ::close(w.fd);
      return false;
    }
    if (n < 0) return true;
    w.head.append(buffer, std::size_t(n));
    if (const std::size_t end = w.head.find("\r\n\r\n"); end != std::string::npos) {
      ready.push(w.fd, std::move(w.head));
      return false;
    }
    if (w.head.size() > kMaxHeadBytes) {
      refuse(w.fd, "431 Request Header Fields Too Large", "a request head is at most 16 kB\n");
      return false;
    }
  }
}

}  // namespace

GateStream::GateStream(int fd, std::string head, const std::atomic<bool>& stopping)
    : fd_(fd), head_(std::move(head)), answer_deadline_(Clock::now() + kAnswerDeadline), stopping_(stopping) {}

GateStream::~GateStream() { ::close(fd_); }

bool GateStream::is_readable() const {
  return read_ < head_.size() || wait_for(fd_, POLLIN, Clock::now() + kHeadDeadline, stopping_);
}

bool GateStream::is_writable() const { return wait_for(fd_, POLLOUT, answer_deadline_, stopping_); }

ssize_t GateStream::read(char* ptr, std::size_t size) {
  if (read_ < head_.size()) {
    const std::size_t n = std::min(size, head_.size() - read_);
    std::memcpy(ptr, head_.data() + read_, n);
    read_ += n;
    return ssize_t(n);
  }
  if (!wait_for(fd_, POLLIN, Clock::now() + kHeadDeadline, stopping_)) return -1;
  return ::recv(fd_, ptr, size, MSG_DONTWAIT);
}

ssize_t GateStream::write(const char* ptr, std::size_t size) {
  std::size_t done = 0;
  while (done < size) {
    if (!wait_for(fd_, POLLOUT, answer_deadline_, stopping_)) return -1;
    const ssize_t n = ::send(fd_, ptr + done, size - done, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) continue;
    if (n <= 0) return -1;
    done += std::size_t(n);
  }
  return ssize_t(size);
}

void GateStream::get_remote_ip_and_port(std::string& ip, int& port) const { address_of(fd_, true, ip, port); }
void GateStream::get_local_ip_and_port(std::string& ip, int& port) const { address_of(fd_, false, ip, port); }

Listener::Listener(const std::string& host, int port) {
  const auto cannot = [&](const std::string& why) {
    throw Error("socnav view: cannot listen on " + host + ":" + std::to_string(port) + " (" + why +
                "): choose another with --port");
  };
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE | AI_NUMERICSERV;
  addrinfo* found = nullptr;
  if (::getaddrinfo(host.c_str(), std::to_string(port).c_str(), &hints, &found) != 0 || !found) {
    cannot("not an address of this machine");
  }
  std::string why = "not an address of this machine";
  for (addrinfo* a = found; a && fd_ < 0; a = a->ai_next) {
    const int fd = ::socket(a->ai_family, a->ai_socktype | SOCK_CLOEXEC | SOCK_NONBLOCK, a->ai_protocol);
    if (fd < 0) continue;
    // SO_REUSEADDR allows a restart while the last run's connections linger; never
    // SO_REUSEPORT, with which a second viewer would share the port
    int yes = 1;
    ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof yes);
    if (::bind(fd, a->ai_addr, a->ai_addrlen) == 0 && ::listen(fd, 1024) == 0) {
      fd_ = fd;
    } else {
      why = errno == EADDRINUSE ? "in use" : std::strerror(errno);
      ::close(fd);
    }
  }
  ::freeaddrinfo(found);
  if (fd_ < 0) cannot(why);
  std::string ip;
  address_of(fd_, false, ip, port_);
}

Listener::~Listener() {
  if (fd_ >= 0) ::close(fd_);
}

void run_gate(const Listener& listener, const std::function<void(GateStream&)>& answer,
              const std::function<bool()>& should_stop) {
  raise_descriptor_limit();
  std::atomic<bool> stopping{false};
  ReadyQueue ready;
  std::vector<std::thread> workers;
  for (int k = 0; k < kWorkers; ++k) {
    workers.emplace_back([&] {
      while (std::optional<Waiting> w = ready.pop()) {
        GateStream stream(w->fd, std::move(w->head), stopping);
        // the routes answer their own failures; whatever escapes costs this connection only
        try {
          answer(stream);
        } catch (const std::exception&) {
        }
      }
    });
  }
  // oldest first: the front gives way when too many wait
  std::list<Waiting> waiting;
  std::vector<pollfd> polled;
  std::vector<std::list<Waiting>::iterator> of_polled;
  while (!should_stop()) {
    polled.assign(1, pollfd{listener.fd(), POLLIN, 0});
    of_polled.clear();
    for (auto it = waiting.begin(); it != waiting.end(); ++it) {
      polled.push_back({it->fd, POLLIN, 0});
      of_polled.push_back(it);
    }
    if (::poll(polled.data(), polled.size(), 100) < 0 && errno != EINTR) break;
    for (std::size_t k = 1; k < polled.size(); ++k) {
      if (polled[k].revents != 0 && !read_some(*of_polled[k - 1], ready)) waiting.erase(of_polled[k - 1]);
    }
    if (polled[0].revents & POLLIN) {
      while (true) {
        const int fd = ::accept4(listener.fd(), nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (fd < 0) break;
        // a frame's headers and body go out as two writes: with Nagle's algorithm the
        // second waits for the client's delayed acknowledgement, 20-40 ms a frame
        int yes = 1;
        ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &yes, sizeof yes);
        if (waiting.size() >= kMaxWaiting) {
          ::close(waiting.front().fd);
          waiting.pop_front();
        }
        waiting.push_back({fd, Clock::now() + kHeadDeadline, {}});
      }
    }
    const Clock::time_point now = Clock::now();
    while (!waiting.empty() && waiting.front().deadline <= now) {
      refuse(waiting.front().fd, "408 Request Timeout", "a request head must arrive within 5 s\n");
      waiting.pop_front();
    }
  }
  for (const Waiting& w : waiting) ::close(w.fd);
  stopping = true;
  ready.stop();
  for (std::thread& t : workers) t.join();
}

}  // namespace socnav::view::detail
